#include "app/studio/curves_model.h"

#include <algorithm>
#include <limits>

#include "app/palette/palette.h"

namespace blendmap::studio {

ui::CurvesModel curvesModel(const Document& doc, const ui::ViewState& view,
                            const std::vector<std::string>& featureNames, const std::vector<SolvedFrame>& primary,
                            const std::vector<SolvedFrame>& baseline, const std::string& primaryName) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const bool showBaseline = view.mode == ui::ViewMode::Independent;
  const std::vector<SolvedFrame>& shown = showBaseline ? baseline : primary;
  const std::string solver = showBaseline ? "independent" : primaryName;
  const bool truth = doc.truthCurves.rows() == doc.numFrames() && doc.truthCurves.cols() == doc.rig.numPoses();
  // The take's truth curve of pose p, beside the series just added (same colour, dashed).
  auto addTruth = [&](ui::CurvesModel& c, int p) {
    if (!truth) return;
    std::vector<float> s(doc.numFrames());
    for (int f = 0; f < doc.numFrames(); ++f) s[f] = static_cast<float>(doc.truthCurves(f, p));
    c.names.push_back(doc.rig.poseNames[p] + " (truth)");
    c.colors.push_back(c.colors.back());
    c.series.push_back(std::move(s));
    c.truth.push_back(1);
  };
  const int nf = doc.numFrames();
  ui::CurvesModel c;
  c.hasTruth = truth;
  const int P = doc.rig.numPoses();
  const core::LabelSet& labels = doc.labels();
  if (view.selectedFeature >= 0 && view.selectedFeature < doc.numFeatures()) {
    const int i = view.selectedFeature;
    c.title = "weights of feature " + featureNames[i] + " (" + solver + ")";
    std::vector<float> peak(P, 0.0f);
    for (const SolvedFrame& fr : shown)
      if (fr.solution.solved()) {
        const int l = fr.solution.pairs().labels[i];
        peak[labels.poseA(l)] = std::max(peak[labels.poseA(l)], fr.solution.pairs().wa[i] + 1e-6f);
        peak[labels.poseB(l)] = std::max(peak[labels.poseB(l)], fr.solution.pairs().wb[i] + 1e-6f);
      }
    std::vector<int> order;
    for (int p = 0; p < P; ++p)
      if (peak[p] > 0) order.push_back(p);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return peak[a] > peak[b]; });
    if (order.size() > 8) order.resize(8);
    for (size_t k = 0; k < order.size(); ++k) {
      const int p = order[k];
      std::vector<float> s(nf, kNaN);
      for (int f = 0; f < nf; ++f) {
        const auto& fs = shown[f].solution;
        if (!fs.solved()) continue;
        const int l = fs.pairs().labels[i];
        s[f] = labels.poseA(l) == p ? fs.pairs().wa[i] : (labels.poseB(l) == p ? fs.pairs().wb[i] : 0.0f);
      }
      c.names.push_back(doc.rig.poseNames[p]);
      c.colors.push_back(palette::lineColorF(static_cast<int>(k)));
      c.series.push_back(std::move(s));
      c.truth.push_back(0);
      addTruth(c, p);
    }
    return c;
  }
  std::vector<int> poses;
  if (view.selectedPose >= 0 && view.selectedPose < P) {
    poses.push_back(view.selectedPose);
    c.title = "mean weight of " + doc.rig.poseNames[view.selectedPose] + " over the face: " + primaryName +
              " and the independent baseline";
  } else {
    std::vector<float> peak(P, 0.0f);
    for (const SolvedFrame& fr : shown)
      if (fr.solution.solved() && fr.stats.meanWeights.size() == P)
        for (int p = 0; p < P; ++p) peak[p] = std::max(peak[p], fr.stats.meanWeights[p]);
    for (int p = 0; p < P; ++p)
      if (peak[p] > 0) poses.push_back(p);
    std::sort(poses.begin(), poses.end(), [&](int a, int b) { return peak[a] > peak[b]; });
    if (poses.size() > 6) poses.resize(6);
    c.title = "mean pose weights over the face (" + solver + "), the six largest";
  }
  for (size_t k = 0; k < poses.size(); ++k) {
    const int p = poses[k];
    const bool both = poses.size() == 1;  // one pose: the primary solve and the baseline
    for (int which = 0; which < (both ? 2 : 1); ++which) {
      const std::vector<SolvedFrame>& src = both ? (which == 0 ? primary : baseline) : shown;
      std::vector<float> s(nf, kNaN);
      for (int f = 0; f < nf; ++f)
        if (src[f].solution.solved() && src[f].stats.meanWeights.size() == P) s[f] = src[f].stats.meanWeights[p];
      c.names.push_back(doc.rig.poseNames[p] + (both ? (which ? " (baseline)" : " (" + primaryName + ")") : ""));
      c.colors.push_back(palette::lineColorF(static_cast<int>(k + which)));
      c.series.push_back(std::move(s));
      c.truth.push_back(0);
    }
    addTruth(c, p);
  }
  return c;
}

}  // namespace blendmap::studio
