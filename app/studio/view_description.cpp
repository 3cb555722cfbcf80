#include "app/studio/view_description.h"

#include <cmath>

namespace blendmap::studio {

core::Json describeView(const ViewSlot& s, const render::ViewRect& r, const render::OrbitCamera& camera,
                        const ui::SolverView& sv, const std::string& solver) {
  core::Json v = core::Json::object();
  v.set("solver", solver);
  core::Json rect = core::Json::array();
  rect.push(r.x);
  rect.push(r.y);
  rect.push(r.width);
  rect.push(r.height);
  v.set("rect", rect);
  core::Json markers = core::Json::array();
  for (Eigen::Index m = 0; m < s.markerPositions.rows(); ++m) {
    Eigen::Vector3f px;
    if (!std::isfinite(s.markerPositions(m, 0))) continue;
    if (!camera.project(s.markerPositions.row(m).transpose(), r.width, r.height, px)) continue;
    if (px.x() < 0 || px.y() < 0 || px.x() >= r.width || px.y() >= r.height) continue;
    core::Json p = core::Json::array();
    p.push(static_cast<double>(r.x + px.x()));
    p.push(static_cast<double>(r.y + px.y()));
    markers.push(p);
  }
  v.set("markers", markers);
  core::Json legend = core::Json::array();
  for (const ui::LegendEntry& e : sv.legend) {
    core::Json le = core::Json::object();
    core::Json c = core::Json::array();
    for (float x : e.color) c.push(static_cast<int>(std::lround(x * 255.0f)));
    le.set("color", c);
    le.set("poses", e.poseA + "+" + e.poseB);
    le.set("coverage", e.coverage);
    legend.push(le);
  }
  v.set("legend", legend);
  core::Json key = core::Json::array();  // the flips colouring's key
  for (const ui::ColorKey::Row& r : sv.key.rows) {
    core::Json row = core::Json::object();
    core::Json c = core::Json::array();
    for (float x : r.color) c.push(static_cast<int>(std::lround(x * 255.0f)));
    row.set("color", c);
    row.set("text", r.text);
    row.set("features", r.features);
    key.push(row);
  }
  v.set("key", key);
  v.set("pose_sets", static_cast<int>(sv.legend.size()));
  v.set("pose_sets_on_face", sv.legendScope.setsOnFace);
  v.set("visible_face_share", sv.legendScope.visibleShare);
  v.set("frame_flips", sv.frame.flips);
  v.set("frame_marker_rms", sv.frame.markerRms);
  v.set("take_label_flips", sv.take.labelFlips);
  return v;
}

core::Json describeMapOverlay(const ViewSlot& s, const render::ViewRect& r, const render::OrbitCamera& camera,
                              const Document& doc, int sel, const MapEdit& shown) {
  core::Json mj = core::Json::object();
  auto put = [&](const char* key, const Eigen::Vector3f& p) {
    Eigen::Vector3f px;
    if (!std::isfinite(p.x()) || !camera.project(p, r.width, r.height, px)) return;
    core::Json a = core::Json::array();
    a.push(static_cast<double>(r.x + px.x()));
    a.push(static_cast<double>(r.y + px.y()));
    mj.set(key, a);
  };
  const int nv = static_cast<int>(s.mesh.positions.rows());
  if (sel >= 0 && sel < s.markerPositions.rows()) {
    mj.set("selected", doc.take.markerNames[sel]);
    put("selected_target", s.markerPositions.row(sel).transpose());
  }
  if (shown.marker >= 0 && shown.from >= 0 && shown.to >= 0 && shown.from < nv && shown.to < nv) {
    mj.set("edited", doc.take.markerNames[shown.marker]);
    put("old_vertex", s.mesh.positions.row(shown.from).transpose());
    put("new_vertex", s.mesh.positions.row(shown.to).transpose());
  }
  return mj;
}

}  // namespace blendmap::studio
