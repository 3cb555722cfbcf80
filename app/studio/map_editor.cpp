#include "app/studio/map_editor.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include "app/studio/cache_key.h"
#include "core/formats/marker_map_edit.h"

namespace blendmap::studio {

namespace fs = std::filesystem;

void MapEditor::reset(bool dirty) {
  undo_.clear();
  shown_ = MapEdit{};
  dirty_ = dirty;
}

const DocumentSource& MapEditor::requestedSource(const Document* doc, const DocumentSource& fallback) const {
  if (queued_) return *queued_;
  if (running_) return source_;
  return doc ? doc->source : fallback;
}

std::vector<int> MapEditor::requestedMarkerVertices(const Document& doc) const {
  return editedMarkerVertices(doc.take, doc.fileMarkerVertices, requestedSource(&doc, doc.source).mapEdits);
}

MapChange MapEditor::remap(const Document& doc, int marker, int vertex) {
  if (marker < 0 || marker >= doc.take.numMarkers()) return {"No such marker.", true, {}};
  if (vertex < 0 || vertex >= doc.rig.numVertices())
    return {"Vertex " + std::to_string(vertex) + " is outside the rig (0.." +
                std::to_string(doc.rig.numVertices() - 1) + ").",
            true,
            {}};
  const std::vector<int> current = requestedMarkerVertices(doc);
  const std::string& name = doc.take.markerNames[marker];
  if (current[marker] == vertex) return {name + " is already on vertex " + std::to_string(vertex), false, {}};
  DocumentSource s = requestedSource(&doc, doc.source);
  setMapOverride(s.mapEdits, name, vertex, doc.fileMarkerVertices[marker]);
  undo_.push_back(MapEdit{marker, current[marker], vertex});
  shown_ = undo_.back();
  dirty_ = true;
  return {name + ": vertex " + std::to_string(current[marker]) + " -> " + std::to_string(vertex) +
              (doc.isFace[vertex] ? ""
                                  : " (no pose moves that vertex: the marker will tell the solver "
                                    "nothing there)") +
              "; rebuilding",
          false, s};
}

MapChange MapEditor::undo(const Document& doc) {
  if (undo_.empty()) return {};
  const MapEdit e = undo_.back();
  undo_.pop_back();
  DocumentSource s = requestedSource(&doc, doc.source);
  const std::string& name = doc.take.markerNames[e.marker];
  setMapOverride(s.mapEdits, name, e.from, doc.fileMarkerVertices[e.marker]);
  shown_ = MapEdit{e.marker, e.to, e.from};
  dirty_ = true;
  return {"undid " + name + " " + std::to_string(e.from) + " -> " + std::to_string(e.to) + "; rebuilding", false, s};
}

void MapEditor::save(Document& doc, const std::string& path) {
  const std::vector<int> vertices = requestedMarkerVertices(doc);
  const core::MarkerMap map = mapToSave(doc, vertices);
  int moved = 0;
  for (size_t m = 0; m < vertices.size(); ++m) moved += vertices[m] != doc.fileMarkerVertices[m];
  const std::string from = doc.source.demo ? std::string("the embedded default")
                                           : (doc.source.map.empty() ? std::string("the v<index> names")
                                                                     : fs::path(doc.source.map).filename().string());
  core::saveMarkerMap(map, path,
                      "corrected in blendmap-studio from " + from + ": " + std::to_string(moved) + " marker" +
                          (moved == 1 ? "" : "s") + " moved");
  doc.fileMap = map;
  doc.map = map;
  doc.fileMarkerVertices = vertices;
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  if (!doc.source.demo) {
    doc.source.map = ec ? path : abs.lexically_normal().string();
    doc.source.mapEdits.clear();  // the file holds them now
  }
  dirty_ = false;
}

bool MapEditor::beginRebuild(const DocumentSource& source) {
  if (running_) {
    queued_ = source;  // started when the running one ends (joining it here could block the UI)
    return false;
  }
  source_ = source;
  running_ = true;
  return true;
}

std::optional<DocumentSource> MapEditor::rebuildDone() {
  running_ = false;
  std::optional<DocumentSource> next = std::move(queued_);
  queued_.reset();
  return next;
}

std::optional<DocumentSource> MapEditor::rebuildFailed() {
  running_ = false;
  if (!undo_.empty()) undo_.pop_back();
  shown_ = MapEdit{};
  std::optional<DocumentSource> next = std::move(queued_);
  queued_.reset();
  return next;
}

void MapEditor::dropLastEdit() {
  if (!undo_.empty()) undo_.pop_back();
}

void MapEditor::cancelRebuilds() {
  running_ = false;
  queued_.reset();
}

void MapEditor::updateOverlay(ViewSlot& slot, const Document& doc, const ui::MapEditState& me) const {
  if (!me.active) return;
  const std::vector<int> vertices = requestedMarkerVertices(doc);
  const int nm = doc.take.numMarkers();
  uint64_t key = mix(mix(slot.builtRevision + 11, static_cast<uint64_t>(slot.builtFrame + 2)),
                     mix(static_cast<uint64_t>(me.marker + 3), reinterpret_cast<uintptr_t>(&doc)));
  key = mix(key, mix(static_cast<uint64_t>(shown_.marker + 5),
                     mix(static_cast<uint64_t>(shown_.from + 7), static_cast<uint64_t>(shown_.to + 9))));
  if (me.marker >= 0 && me.marker < nm) key = mix(key, static_cast<uint64_t>(vertices[me.marker] + 13));
  key = mix(key, static_cast<uint64_t>(slot.mesh.positions.rows()));
  if (key == slot.builtMapKey) return;
  slot.builtMapKey = key;
  const render::Points3f& mesh = slot.mesh.positions;
  const int nv = static_cast<int>(mesh.rows());
  std::vector<Eigen::RowVector3f> pts, cols, lines, lineCols, halo;
  auto vertexAt = [&](int v) { return v >= 0 && v < nv ? Eigen::RowVector3f(mesh.row(v)) : Eigen::RowVector3f(); };
  const Eigen::RowVector3f oldColor(1.0f, 0.32f, 0.18f), newColor(0.2f, 1.0f, 0.35f), selColor(1.0f, 0.85f, 0.1f),
      vertColor(0.1f, 0.85f, 1.0f);
  if (shown_.marker >= 0 && shown_.from >= 0 && shown_.to >= 0 && shown_.from < nv && shown_.to < nv) {
    pts.push_back(vertexAt(shown_.from));
    cols.push_back(oldColor);
    pts.push_back(vertexAt(shown_.to));
    cols.push_back(newColor);
    lines.push_back(vertexAt(shown_.from));
    lines.push_back(vertexAt(shown_.to));
    lineCols.push_back(oldColor);
    lineCols.push_back(newColor);
  }
  if (me.marker >= 0 && me.marker < nm) {
    const int v = vertices[me.marker];
    if (v >= 0 && v < nv && !(shown_.marker == me.marker && shown_.to == v)) {
      pts.push_back(vertexAt(v));
      cols.push_back(vertColor);
    }
    if (me.marker < slot.markerPositions.rows() && std::isfinite(slot.markerPositions(me.marker, 0))) {
      const Eigen::RowVector3f t = slot.markerPositions.row(me.marker);
      halo.push_back(t);
      if (v >= 0 && v < nv) {
        lines.push_back(t);
        lines.push_back(vertexAt(v));
        lineCols.push_back(selColor);
        lineCols.push_back(selColor);
      }
    }
  }
  auto fill = [](render::Points3f& out, const std::vector<Eigen::RowVector3f>& rows) {
    out.resize(static_cast<Eigen::Index>(rows.size()), 3);
    for (size_t k = 0; k < rows.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = rows[k];
  };
  fill(slot.mapHalo.positions, halo);
  slot.mapHalo.colors = render::Points3f::Zero(slot.mapHalo.positions.rows(), 3);
  for (Eigen::Index k = 0; k < slot.mapHalo.colors.rows(); ++k) slot.mapHalo.colors.row(k) = selColor;
  slot.mapHalo.size = 24.0f;
  fill(slot.mapPoints.positions, pts);
  fill(slot.mapPoints.colors, cols);
  slot.mapPoints.size = 12.0f;
  fill(slot.mapLines.positions, lines);
  fill(slot.mapLines.colors, lineCols);
  slot.mapHalo.overlay = slot.mapPoints.overlay = slot.mapLines.overlay = true;
  slot.mapHalo.dirty = slot.mapPoints.dirty = slot.mapLines.dirty = render::kDirtyAll;
}

void MapEditor::fillModel(const Document* doc, const ui::MapEditState& me, const ViewSlot* slots, int numViews,
                          const std::vector<render::ViewRect>& rects, const render::OrbitCamera& camera,
                          ui::MapEditorModel& mm) const {
  mm.rebuilding = rebuilding();
  if (!mm.rebuilding) {
    mm.rebuildProgress = 0.0;
    mm.rebuildStage.clear();
  }
  if (!doc) return;
  const core::Take& take = doc->take;
  const int nm = take.numMarkers();
  if (static_cast<int>(mm.markers.size()) != nm) {
    mm.markers = take.markerNames;
    mm.heldOut.assign(nm, 1);
    for (int m : doc->retargeter->featureMarkers()) mm.heldOut[m] = 0;
  }
  mm.vertices = requestedMarkerVertices(*doc);
  mm.fileVertices = doc->fileMarkerVertices;
  mm.edited = 0;
  for (int m = 0; m < nm; ++m) mm.edited += mm.vertices[m] != mm.fileVertices[m];
  mm.unsaved = dirty_;
  mm.mapPath = doc->source.demo ? "" : doc->source.map;
  mm.canUndo = !undo_.empty();
  mm.undoText.clear();
  if (mm.canUndo) {
    const MapEdit& e = undo_.back();
    mm.undoText = take.markerNames[e.marker] + " " + std::to_string(e.from) + " -> " + std::to_string(e.to);
  }
  mm.lastMarker = shown_.marker;
  mm.lastFrom = shown_.from;
  mm.lastTo = shown_.to;
  // Errors on the shown frame (first viewport): target marker to its vertex on the blended mesh.
  const ViewSlot& slot = slots[0];
  mm.error.assign(nm, std::numeric_limits<float>::quiet_NaN());
  const int nv = static_cast<int>(slot.mesh.positions.rows());
  for (int m = 0; m < nm && m < slot.markerPositions.rows(); ++m) {
    const int v = doc->markerVertices[m];
    if (v < 0 || v >= nv || !std::isfinite(slot.markerPositions(m, 0))) continue;
    mm.error[m] = (slot.markerPositions.row(m) - slot.mesh.positions.row(v)).norm();
  }
  if (!me.active)
    mm.hint.clear();
  else if (me.marker < 0)
    mm.hint = "click a marker in the viewport, or choose one below";
  else if (me.pickingVertex)
    mm.hint = "click the face where " + take.markerNames[me.marker] + " belongs (Esc: keep it)";
  else
    mm.hint = take.markerNames[me.marker] + " selected; click another marker, or Re-pick to move it again";
  // Names beside the markers.
  mm.labels.clear();
  if (!me.active || !me.showNames) return;
  for (int i = 0; i < numViews && i < static_cast<int>(rects.size()); ++i) {
    const ViewSlot& s = slots[i];
    const render::ViewRect& r = rects[i];
    const int snv = static_cast<int>(s.mesh.positions.rows());
    for (int m = 0; m < nm; ++m) {
      const int v = mm.vertices[m];
      const int shownVertex = doc->markerVertices[m];
      if (shownVertex >= 0 && shownVertex < static_cast<int>(s.visible.size()) && !s.visible[shownVertex] &&
          m != me.marker)
        continue;  // behind the head: its name would only clutter the view
      Eigen::Vector3f p;
      if (m < s.markerPositions.rows() && std::isfinite(s.markerPositions(m, 0)))
        p = s.markerPositions.row(m).transpose();
      else if (v >= 0 && v < snv)
        p = s.mesh.positions.row(v).transpose();
      else
        continue;
      Eigen::Vector3f px;
      if (!camera.project(p, r.width, r.height, px)) continue;
      if (px.x() < 0 || px.y() < 0 || px.x() >= r.width || px.y() >= r.height) continue;
      mm.labels.push_back(ui::ScreenLabel{i, px.x(), px.y(), take.markerNames[m], m == me.marker});
    }
  }
}

}  // namespace blendmap::studio
