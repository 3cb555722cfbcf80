#include "app/studio/view_slot.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>

#include "app/studio/cache_key.h"
#include "app/studio/face_coloring.h"
#include "app/studio/visibility.h"

namespace blendmap::studio {

namespace {
render::Points3f toFloat(const Eigen::MatrixXd& m) {
  return m.cast<float>();
}
}  // namespace

void resetSlot(ViewSlot& s, const Document& doc) {
  s.mesh.triangles = doc.triangles;
  s.mesh.edges = doc.edges;
  s.mesh.setPositions(toFloat(doc.rig.neutral));
  s.mesh.setColors(render::Points3f::Constant(doc.rig.numVertices(), 3, 0.7f));
  s.mesh.dirty = render::kDirtyAll;
  s.hasSolution = false;
  s.targets.positions.resize(0, 3);
  s.reconstructed.positions.resize(0, 3);
  s.errors.positions.resize(0, 3);
}

uint64_t coloringKey(const ui::ViewState& view) {
  uint64_t h = static_cast<uint64_t>(view.coloring.kind) + 1;
  h = mix(h, std::hash<std::string>()(view.coloring.pose));
  h = mix(h, std::hash<double>()(view.errorScale));
  return h;
}

bool updateSlotGeometry(ViewSlot& slot, const Document& doc, const SolveScheduler& scheduler, int f) {
  const core::Retargeter& r = *doc.retargeter;
  const uint64_t rev = scheduler.frameRevision(slot.baseline, f);
  if (slot.builtDoc == &doc && slot.builtFrame == f && slot.builtRevision == rev) return false;
  SolvedFrame sf;
  slot.hasSolution = scheduler.frame(slot.baseline, f, sf);
  render::Points3f positions;
  if (slot.hasSolution) {
    slot.current = sf;
    slot.setKeys = setsOnFace(doc, sf.solution);
    positions = toFloat(r.blendFrame(sf.solution));
    SolvedFrame prev;
    slot.previous = (f > 0 && scheduler.frame(slot.baseline, f - 1, prev)) ? prev.solution : core::FrameSolution{};
  } else {
    slot.current = SolvedFrame{};
    slot.setKeys.clear();
    slot.previous = core::FrameSolution{};
    positions = toFloat(doc.rig.neutral);
  }
  slot.mesh.setPositions(positions);
  const Eigen::MatrixXd targets = r.targetPositions(f);
  slot.markerPositions = toFloat(targets);
  const int nm = static_cast<int>(targets.rows());
  std::vector<int> present;
  for (int m = 0; m < nm; ++m)
    if (std::isfinite(targets(m, 0))) present.push_back(m);
  const int np = static_cast<int>(present.size());
  slot.targetMarkers = present;
  slot.targets.positions.resize(np, 3);
  slot.targets.colors = render::Points3f::Constant(np, 3, 0.97f);
  slot.targets.size = 9.0f;
  slot.reconstructed.positions.resize(nm, 3);
  for (int m = 0; m < nm; ++m) slot.reconstructed.positions.row(m) = positions.row(r.markerVertices()[m]);
  slot.reconstructed.colors = render::Points3f::Zero(nm, 3);
  slot.reconstructed.colors.col(0).setConstant(0.15f);
  slot.reconstructed.colors.col(1).setConstant(0.45f);
  slot.reconstructed.colors.col(2).setConstant(1.0f);
  slot.reconstructed.size = 6.0f;
  slot.errors.positions.resize(2 * np, 3);
  slot.errors.colors.resize(2 * np, 3);
  for (int k = 0; k < np; ++k) {
    const int m = present[k];
    slot.targets.positions.row(k) = slot.markerPositions.row(m);
    slot.errors.positions.row(2 * k) = slot.reconstructed.positions.row(m);
    slot.errors.positions.row(2 * k + 1) = slot.markerPositions.row(m);
  }
  slot.targets.dirty = slot.reconstructed.dirty = slot.errors.dirty = render::kDirtyAll;
  slot.builtDoc = &doc;
  slot.builtFrame = f;
  slot.builtRevision = rev;
  slot.builtColoring = 0;
  return true;
}

ui::FrameMetrics slotFrameMetrics(const ViewSlot& slot) {
  ui::FrameMetrics m;
  if (!slot.hasSolution) return m;
  const FrameStats& st = slot.current.stats;
  m.valid = true;
  m.stale = slot.current.status != ui::FrameStatus::Solved;
  m.energy = st.energy;
  m.markerRms = st.markerRms();
  m.denseRms = st.denseRms();
  m.flips = st.flips;
  m.poseSets = st.poseSets;
  m.poses = st.poses;
  return m;
}

void setMarkerOutlines(ViewSlot& slot, const Document& doc) {
  const std::vector<int>& mv = doc.retargeter->markerVertices();
  const render::Points3f& face = slot.mesh.colors;
  auto under = [&](int m) {
    const int v = mv[m];
    return v >= 0 && v < face.rows() ? palette::Color{face(v, 0), face(v, 1), face(v, 2)} : palette::skinColor();
  };
  auto fill = [&](render::PointLayer& layer, auto markerOfRow) {
    layer.outlines.resize(layer.positions.rows(), 3);
    for (int k = 0; k < layer.positions.rows(); ++k)
      layer.outlines.row(k) = colorRow(palette::contrastOutline(under(markerOfRow(k))));
    layer.dirty |= render::kDirtyColors;
  };
  fill(slot.targets, [&](int k) { return slot.targetMarkers[k]; });
  fill(slot.reconstructed, [](int k) { return k; });
}

bool updateSlotColors(ViewSlot& slot, const Document& doc, const ui::ViewState& view, int frame,
                      const palette::PoseSetColors& palette) {
  const uint64_t ck = coloringKey(view);
  if (slot.builtColoring == ck) return false;
  if (slot.hasSolution) {
    ColoringInputs in;
    in.doc = &doc;
    in.solution = &slot.current.solution;
    in.previous = slot.previous.solved() ? &slot.previous : nullptr;
    in.stats = &slot.current.stats;
    in.mesh = &slot.mesh.positions;
    in.frame = frame;
    in.errorScale = view.errorScale;
    ColoringResult c = colorFace(in, view.coloring, palette);
    slot.mesh.setColors(c.colors);
    slot.bar = c.bar;
    slot.key = c.key;
    slot.categorical = c.categorical;
  } else {
    slot.mesh.setColors(render::Points3f::Constant(doc.rig.numVertices(), 3, 0.7f));
    slot.bar = ui::ColorBar{};
    slot.key = ui::ColorKey{};
    slot.categorical = false;
  }
  slot.builtLegendKey = 0;
  const int np = static_cast<int>(slot.targets.positions.rows());
  for (int k = 0; k < np; ++k) {
    const float e = (slot.errors.positions.row(2 * k + 1) - slot.errors.positions.row(2 * k)).norm();
    const Eigen::RowVector3f c = colorRow(palette::errorRamp(static_cast<float>(e / std::max(view.errorScale, 1e-12))));
    slot.errors.colors.row(2 * k) = c;
    slot.errors.colors.row(2 * k + 1) = c;
  }
  slot.errors.dirty |= render::kDirtyColors;
  setMarkerOutlines(slot, doc);
  slot.builtColoring = ck;
  return true;
}

void updateSlotLegend(ViewSlot& slot, const Document& doc, const render::OrbitCamera& camera,
                      const render::ViewRect& rect, const palette::PoseSetColors& palette, ui::SolverView& sv) {
  if (!slot.hasSolution) {
    sv.legend.clear();
    sv.legendScope = ui::LegendScope{};
    return;
  }
  uint64_t key = mix(mix(slot.builtRevision + 1, static_cast<uint64_t>(slot.builtFrame + 1)),
                     mix(reinterpret_cast<uintptr_t>(&doc), slot.builtColoring));
  key =
      mix(key, mix(static_cast<uint64_t>(rect.width) * 65536u + static_cast<uint64_t>(rect.height), cameraKey(camera)));
  if (key == slot.builtLegendKey) return;
  slot.builtLegendKey = key;
  const auto t0 = std::chrono::steady_clock::now();
  slot.visible = visibleVertices(slot.mesh.positions, slot.mesh.normals, doc.triangles, camera, rect.width, rect.height,
                                 &doc.isFace);
  slot.visibilityMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  sv.legend = poseSetLegend(doc, slot.current.solution, palette, &slot.visible, &sv.legendScope);
}

render::ViewContent slotContent(ViewSlot& s, const ui::ViewState& view) {
  render::ViewContent c;
  c.mesh = &s.mesh;
  if (view.layers.errors) c.lines.push_back(&s.errors);
  if (view.layers.reconstructed) c.points.push_back(&s.reconstructed);
  if (view.layers.targets) c.points.push_back(&s.targets);
  if (view.mapEdit.active) {
    c.lines.push_back(&s.mapLines);
    c.points.push_back(&s.mapHalo);
    c.points.push_back(&s.mapPoints);
  }
  return c;
}

render::DrawStyle slotStyle(const ViewSlot& slot, const ui::ViewState& view) {
  render::DrawStyle st;
  st.showMesh = view.layers.mesh;
  st.wireframe = view.layers.wireframe;
  st.lit = view.layers.lit;
  st.categorical = slot.categorical;
  return st;
}

}  // namespace blendmap::studio
