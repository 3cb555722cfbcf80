#include "app/studio/face_coloring.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace blendmap::studio {

namespace {
void setRow(render::Points3f& c, int v, const palette::Color& rgb) {
  c.row(v) = colorRow(rgb);
}

ui::ColorBar makeBar(const std::string& title, double lo, double hi, palette::Color (*map)(float)) {
  ui::ColorBar bar;
  bar.visible = true;
  bar.title = title;
  bar.min = lo;
  bar.max = hi;
  for (int k = 0; k <= 32; ++k) bar.colors.push_back(map(k / 32.0f));
  return bar;
}
}  // namespace

uint64_t labelKey(const core::LabelSet& labels, int label) {
  return palette::poseSetKey(labels.poseA(label), labels.poseB(label));
}

std::vector<uint64_t> setsOnFace(const Document& doc, const core::FrameSolution& solution) {
  std::vector<char> owns(doc.numFeatures(), 0);
  for (int v : doc.faceVertices)
    if (doc.owner[v] >= 0) owns[doc.owner[v]] = 1;
  std::vector<uint64_t> keys;
  for (int i = 0; i < doc.numFeatures(); ++i)
    if (owns[i]) keys.push_back(labelKey(doc.labels(), solution.pairs().labels[i]));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

ColoringResult colorFace(const ColoringInputs& in, const ui::Coloring& coloring,
                         const palette::PoseSetColors& palette) {
  const Document& doc = *in.doc;
  const core::FrameSolution& sol = *in.solution;
  const core::LabelSet& labels = doc.labels();
  const int nv = doc.rig.numVertices();
  ColoringResult out;
  out.colors.resize(nv, 3);
  const palette::Color skin = palette::skinColor();
  for (int v = 0; v < nv; ++v) setRow(out.colors, v, skin);

  switch (coloring.kind) {
    case ui::ColoringKind::Plain:
      break;
    case ui::ColoringKind::PoseSet: {
      out.categorical = true;
      for (int v = 0; v < nv; ++v) {
        const int i = doc.owner[v];
        if (i >= 0 && doc.isFace[v]) setRow(out.colors, v, palette.color(labelKey(labels, sol.pairs().labels[i])));
      }
      break;
    }
    case ui::ColoringKind::Flips: {
      out.categorical = true;
      const bool first = !in.previous || !in.previous->solved();
      std::vector<char> changed(doc.numFeatures(), 0);
      for (int i = 0; i < doc.numFeatures() && !first; ++i)
        changed[i] = in.previous->pairs().labels[i] != sol.pairs().labels[i];
      for (int v = 0; v < nv; ++v) {
        const int i = doc.owner[v];
        if (i < 0 || !doc.isFace[v]) continue;
        setRow(
            out.colors, v,
            first ? palette::flipFirstColor() : (changed[i] ? palette::flipChangedColor() : palette::flipSameColor()));
      }
      const int nChanged = static_cast<int>(std::count(changed.begin(), changed.end(), 1));
      out.key.visible = true;
      out.key.title = first ? "flips: the first frame solved" : "flips since the previous frame";
      if (first) {
        out.key.rows.push_back({palette::flipFirstColor(), "no previous frame to compare", doc.numFeatures()});
      } else {
        out.key.rows.push_back({palette::flipChangedColor(), "pose set changed", nChanged});
        out.key.rows.push_back({palette::flipSameColor(), "pose set kept", doc.numFeatures() - nChanged});
      }
      out.key.rows.push_back({skin, "no feature's patch (skin)", -1});
      break;
    }
    case ui::ColoringKind::Weight: {
      const int pose = doc.rig.poseIndex(coloring.pose);
      if (pose < 0) break;
      const Eigen::VectorXf field = doc.retargeter->blender().poseWeightField(labels, sol.pairs(), pose);
      for (int v = 0; v < nv; ++v) setRow(out.colors, v, palette::viridis(field[v]));
      out.bar = makeBar("W(" + coloring.pose + ")", 0.0, 1.0, palette::viridis);
      break;
    }
    case ui::ColoringKind::Error: {
      const double scale = std::max(in.errorScale, 1e-12);
      const bool dense = in.mesh && !doc.truth.empty() && in.frame < static_cast<int>(doc.truth.size());
      if (dense) {
        const Eigen::MatrixXd& truth = doc.truth[in.frame];
        for (int v = 0; v < nv; ++v) {
          const Eigen::Vector3d d = in.mesh->row(v).cast<double>().transpose() - truth.row(v).transpose();
          setRow(out.colors, v, palette::errorRamp(static_cast<float>(d.norm() / scale)));
        }
        out.bar = makeBar("error vs truth (rig units)", 0.0, scale, palette::errorRamp);
      } else if (in.stats && in.stats->featureError.size() == doc.numFeatures()) {
        for (int v = 0; v < nv; ++v) {
          const int i = doc.owner[v];
          if (i < 0 || !doc.isFace[v]) continue;
          const float e = in.stats->featureError[i];
          if (std::isfinite(e)) setRow(out.colors, v, palette::errorRamp(static_cast<float>(e / scale)));
        }
        out.bar = makeBar("marker error (rig units)", 0.0, scale, palette::errorRamp);
      }
      break;
    }
  }
  return out;
}

std::vector<ui::LegendEntry> poseSetLegend(const Document& doc, const core::FrameSolution& solution,
                                           const palette::PoseSetColors& palette, const std::vector<char>* visible,
                                           ui::LegendScope* scope) {
  const core::LabelSet& labels = doc.labels();
  const bool haveArea = doc.vertexArea.size() == doc.owner.size();
  std::unordered_map<int, ui::LegendEntry> entries;
  std::vector<char> onFace(labels.size(), 0);
  double shown = 0.0, whole = 0.0;
  for (int v : doc.faceVertices) {
    const int i = doc.owner[v];
    if (i < 0) continue;
    const double a = haveArea ? doc.vertexArea[v] : 1.0;
    const int l = solution.pairs().labels[i];
    onFace[l] = 1;
    whole += a;
    if (visible && !(*visible)[v]) continue;
    entries[l].coverage += a;
    shown += a;
  }
  for (int i = 0; i < doc.numFeatures(); ++i) {
    auto it = entries.find(solution.pairs().labels[i]);
    if (it != entries.end()) it->second.features += 1;
  }
  std::vector<ui::LegendEntry> out;
  const double total = shown > 0.0 ? shown : 1.0;
  for (auto& [label, e] : entries) {
    e.label = label;
    e.coverage /= total;
    e.poseA = doc.rig.poseNames[labels.poseA(label)];
    e.poseB = doc.rig.poseNames[labels.poseB(label)];
    out.push_back(e);
  }
  std::sort(out.begin(), out.end(), [](const ui::LegendEntry& a, const ui::LegendEntry& b) {
    return a.coverage != b.coverage ? a.coverage > b.coverage : a.label < b.label;
  });
  for (auto& e : out) e.color = palette.color(labelKey(labels, e.label));
  if (scope) {
    scope->inView = visible != nullptr;
    scope->visibleShare = whole > 0.0 ? shown / whole : 0.0;
    scope->setsOnFace = static_cast<int>(std::count(onFace.begin(), onFace.end(), 1));
  }
  return out;
}

}  // namespace blendmap::studio
