#include "app/eval/eval_figures.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "app/eval/face_render.h"
#include "app/eval/plot.h"
#include "app/palette/palette.h"

namespace blendmap::app {

double takeError(const EvalTake& take, const EvalRun& run) {
  if (!run.error.empty()) return std::nan("");
  const auto& m = run.metrics;
  return take.truth.empty() ? m.heldoutMarkerRms : m.denseRms / m.denseRmsDoNothing;
}

std::string takeErrorName(const EvalTake& take) {
  return take.truth.empty() ? "held-out marker RMS (cm)" : "dense RMS / do-nothing RMS";
}

int expressiveFrame(const core::Retargeter& r) {
  int best = 0;
  double bestV = -1;
  for (int f = 0; f < r.numFrames(); ++f) {
    const Eigen::MatrixXd D = r.featureDisplacements(f);
    double s = 0;
    int n = 0;
    for (int i = 0; i < D.rows(); ++i)
      if (!std::isnan(D(i, 0))) s += D.row(i).norm(), ++n;
    if (n && s / n > bestV) bestV = s / n, best = f;
  }
  return best;
}

Image renderPoseSets(const core::Retargeter& r, const core::TakeSolution& sol, int frame, int first, int last,
                     const std::string& caption) {
  const core::Rig& rig = r.rig();
  const core::FrameSolution& fs = sol.frames[frame];
  const core::PoseSetFrame* sets = std::get_if<core::PoseSetFrame>(&fs);
  std::vector<uint64_t> mask(r.numFeatures());
  for (int i = 0; i < r.numFeatures(); ++i) {
    if (sets && !sets->sets.empty()) {
      mask[i] = sets->sets.mask(i);
    } else {
      const int l = fs.pairs().labels[i];
      mask[i] = palette::poseSetKey(r.labels().poseA(l), r.labels().poseB(l));
    }
  }
  std::vector<Rgb> colors(rig.numVertices(), Rgb{200, 200, 200});
  for (int v = first; v <= last; ++v) {
    const int i = r.blender().dominantFeature(v);
    if (i >= 0) colors[v] = palette::toRgb8(palette::poseSetColor(mask[i]));  // the studio's colour of the set
  }
  Eigen::MatrixXd mesh;
  r.blendFrame(fs, mesh);
  std::vector<MarkerDot> dots;
  for (int v : r.featureVertices()) dots.push_back({mesh.row(v).transpose(), {20, 20, 20}, 1.6, false, ""});
  FaceView view;
  view.width = 300, view.height = 350;
  view.firstVertex = first, view.lastVertex = last;
  Image face = renderFace(rig, mesh, colors, dots, view, rig.neutral);
  Image out(face.width(), face.height() + 30);
  out.paste(face, 0, 30);
  out.text(4, 4, caption, {0, 0, 0});
  return out;
}

namespace {
const EvalRun* findRun(const std::vector<EvalRun>& runs, const std::string& name) {
  for (const auto& r : runs)
    if (r.variant.name == name) return &r;
  return nullptr;
}
std::string sweepLabel(const EvalRun& r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", r.variant.sweep);
  return buf;
}
}  // namespace

std::vector<std::string> writeTakeFigures(const EvalTake& take, const std::vector<EvalRun>& runs,
                                          const std::vector<std::string>& featured,
                                          const std::vector<PoseSetPanel>& panels, const std::string& outDir) {
  std::vector<std::string> written;
  // Families in order of appearance.
  std::vector<std::string> families;
  for (const auto& r : runs)
    if (std::find(families.begin(), families.end(), r.variant.family) == families.end())
      families.push_back(r.variant.family);
  const std::string yName = takeErrorName(take);
  for (int which = 0; which < 2; ++which) {
    Plot p;
    p.title = take.name + (which == 0 ? ": error vs label flips" : ": error vs poses per frame");
    p.xLabel = which == 0 ? "label flips per feature per frame (log)" : "poses per frame (global: active, w > 0.01)";
    p.yLabel = yName;
    p.logX = which == 0;
    int c = 0;
    for (const auto& fam : families) {
      PlotSeries s;
      s.name = fam;
      s.color = palette::lineColor(c++);
      bool global = false;
      for (const auto& r : runs) {
        if (r.variant.family != fam || !r.error.empty()) continue;
        global |= !r.labels;
        const double x =
            which == 0 ? r.metrics.labelFlips : (r.labels ? r.metrics.posesPerFrame : r.metrics.activePosesPerFrame);
        s.x.push_back(x);
        s.y.push_back(takeError(take, r));
        s.pointLabels.push_back(sweepLabel(r));
      }
      if (global && which == 0) {
        // No labels: the best global run as a reference line.
        double best = std::nan("");
        for (double y : s.y) best = std::isnan(best) ? y : std::min(best, y);
        if (std::isfinite(best)) p.references.push_back({best, fam + " (best; no labels)", s.color});
        if (std::isfinite(best)) p.references.push_back({1.25 * best, "1.25 x " + fam, {150, 150, 150}});
        continue;
      }
      if (!s.x.empty()) p.series.push_back(std::move(s));
    }
    const std::string name = take.name + (which == 0 ? "_error_vs_flips.png" : "_error_vs_poses.png");
    renderPlot(p).writePng(outDir + "/" + name);
    written.push_back(name);
  }
  {
    Plot p;
    p.title = take.name + ": error over time";
    p.xLabel = "frame";
    p.yLabel = take.truth.empty() ? "held-out marker RMS per frame (cm)" : "dense RMS per frame (rig units)";
    p.width = 900;
    int c = 0;
    for (const auto& name : featured) {
      const EvalRun* r = findRun(runs, name);
      if (!r || !r->error.empty()) continue;
      PlotSeries s;
      s.name = name;
      s.color = palette::lineColor(c++);
      s.markers = false;
      s.thickness = 1.2;
      const std::vector<double>& y = take.truth.empty() ? r->frameHeldout : r->metrics.frameDenseRms;
      for (size_t f = 0; f < y.size(); ++f)
        s.x.push_back(static_cast<double>(take.take->frameNumbers[f])), s.y.push_back(y[f]);
      p.series.push_back(std::move(s));
    }
    const std::string name = take.name + "_over_time.png";
    renderPlot(p).writePng(outDir + "/" + name);
    written.push_back(name);
  }
  std::vector<const PoseSetPanel*> chosen;
  for (const auto& name : featured)
    for (const auto& pnl : panels)
      if (pnl.variant == name) chosen.push_back(&pnl);
  if (!chosen.empty()) {
    int w = 0, h = 0;
    for (auto* pnl : chosen) w += pnl->image.width(), h = std::max(h, pnl->image.height());
    Image all(w, h + 20);
    all.text(4, 4, take.name + ": pose set of each vertex's dominant feature (equal colour = equal set)", {0, 0, 0});
    int x = 0;
    for (auto* pnl : chosen) all.paste(pnl->image, x, 20), x += pnl->image.width();
    const std::string name = take.name + "_pose_sets.png";
    all.writePng(outDir + "/" + name);
    written.push_back(name);
  }
  return written;
}

}  // namespace blendmap::app
