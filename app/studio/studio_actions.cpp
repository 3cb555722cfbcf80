// StudioApp's ui::Actions: what the panels, the keyboard and the mouse ask of the app. Each action checks that it
// applies (a document is open, nothing is loading), does its part through the app's components (the playback
// clock, the map editor, sessions, export) and reports in the status line or, when something went wrong, in the
// message box (error()).

#include <algorithm>
#include <filesystem>

#include "app/studio/picking.h"
#include "app/studio/studio_app.h"

namespace blendmap::studio {

namespace fs = std::filesystem;

void StudioApp::error(const std::string& message) {
  if (!model_.errorMessage.empty()) model_.errorMessage += "\n\n";
  model_.errorMessage += message;
  model_.statusLine = message.substr(0, message.find('\n'));
}

// --- Files ------------------------------------------------------------------------------------------------------

void StudioApp::open(ui::FileKind kind, const std::string& path) {
  if (path.empty()) return;
  if (kind != ui::FileKind::Session) {
    recent_.add(path);
    recent_.save();
    model_.recentFiles = recent_.list();
  }
  DocumentSource s = pendingSource_;
  auto ready = [&] {
    if (s.rig.empty()) {
      pendingSource_ = s;
      model_.statusLine = "take chosen; now open its rig (File > Open rig)";
      return;
    }
    if (s.take.empty()) {
      pendingSource_ = s;
      model_.statusLine = "rig chosen; now open a take (File > Open take)";
      return;
    }
    startLoad(s);
    markUnsaved();
  };
  switch (kind) {
    case ui::FileKind::Rig:
      if (s.demo) s = DocumentSource{}, s.demo = false;
      s.rig = path;
      ready();
      break;
    case ui::FileKind::Take: {
      if (s.demo) s = DocumentSource{}, s.demo = false;
      s.take = path;
      // `blendmap synth` and `blendmap demo` write map.csv and truth.pc2 beside the take: use them.
      std::error_code ec;
      const fs::path dir = fs::path(path).parent_path();
      if (s.map.empty() && fs::exists(dir / "map.csv", ec)) s.map = (dir / "map.csv").string();
      if (s.truth.empty() && fs::exists(dir / "truth.pc2", ec)) s.truth = (dir / "truth.pc2").string();
      ready();
      break;
    }
    case ui::FileKind::Map:
      if (s.demo) return error("The embedded default has its own marker map; open a rig and a take first.");
      s.map = path;
      ready();
      break;
    case ui::FileKind::Truth:
      if (s.demo) return error("The embedded default has its own truth; open a rig and a take first.");
      s.truth = path;
      ready();
      break;
    case ui::FileKind::Session: {
      try {
        Session session = loadSessionFile(path);
        model_.sessionPath = path;
        recent_.add(path);
        recent_.save();
        model_.recentFiles = recent_.list();
        const std::vector<std::string> missing = missingFiles(session.source);
        if (!missing.empty()) {
          applySession(session);
          if (doc_ && scheduler_) setParams(params_);
          std::string list;
          for (const auto& m : missing) list += "  " + m + "\n";
          error("The session " + fs::path(path).filename().string() +
                " refers to files that are not there (moved or deleted):\n" + list +
                "\nIts parameters, camera and view were applied to the scene that is open (" +
                (doc_ ? doc_->source.displayName() : std::string("none yet")) +
                "). Open the files from their new place with File > Open, then save the session again (Ctrl+S).");
          model_.unsaved = true;
        } else if (doc_ && session.source == doc_->source) {
          applySession(session);
          setParams(params_);
          model_.unsaved = false;
        } else {
          sessionAfterLoad_ = session;
          params_ = editParams_ = session.params;
          startLoad(session.source);
        }
      } catch (const std::exception& e) {
        error(std::string("Could not open the session:\n") + e.what());
      }
      break;
    }
  }
}

void StudioApp::openDemo() {
  startLoad(DocumentSource{});
  markUnsaved();
}

void StudioApp::saveSession(const std::string& path) {
  const std::string p = path.empty() ? model_.sessionPath : path;
  if (p.empty()) return error("Choose where to save the session (File > Save session as).");
  try {
    saveSessionFile(currentSession(), p);
    model_.sessionPath = p;
    model_.unsaved = false;
    recent_.add(p);
    recent_.save();
    model_.recentFiles = recent_.list();
    model_.statusLine = "saved " + p;
  } catch (const std::exception& e) {
    error(std::string("Could not save the session: ") + e.what());
  }
}

void StudioApp::exportResult(core::SolverKind solver, const std::string& folder) {
  if (!doc_) return error("Nothing to export yet.");
  if (folder.empty()) return error("Choose a folder to export into.");
  if (solver == core::SolverKind::Bp && params_.solver != core::SolverKind::Bp)
    return error("The solver is set to independent; set it to BP in Parameters to export a BP result.");
  exportQueued_ = std::make_pair(solver, folder);
  model_.exporting = true;
  model_.exportText = "export waits for the solve to finish";
}

void StudioApp::exportPng(const std::string& path) {
  if (path.empty()) return;
  pngRequest_ = path;
}

// --- Solving and time ---------------------------------------------------------------------------------------------

void StudioApp::setParams(const core::SolveParams& params) {
  if (!doc_ || !scheduler_) {
    params_ = editParams_ = params;
    return;
  }
  try {
    model_.lastVisibleSolveMs = scheduler_->setParams(params, clock_.state().frame);
    params_ = editParams_ = params;
    markUnsaved();
  } catch (const std::exception& e) {
    editParams_ = params_;
    error(e.what());
  }
}

void StudioApp::setFrame(int frame) {
  if (!doc_) return;
  clock_.setFrame(frame, doc_->numFrames(), now_);
}

void StudioApp::togglePlay() {
  if (!doc_) return;
  clock_.togglePlay(doc_->numFrames(), now_);
}

void StudioApp::step(int delta) {
  if (!doc_) return;
  clock_.step(delta, doc_->numFrames(), now_);
}

void StudioApp::jumpToNextPop() {
  if (!doc_) return;
  auto it = std::upper_bound(pops_.begin(), pops_.end(), clock_.state().frame);
  if (it == pops_.end()) it = pops_.begin();
  if (it == pops_.end()) {
    model_.statusLine = "no label pops among the solved frames";
    return;
  }
  clock_.state().playing = false;
  setFrame(*it);
}

// --- View -----------------------------------------------------------------------------------------------------------

void StudioApp::viewChanged() {
  markUnsaved();
  inspectorKey_ = 0;
  modelRevision_ = 0;  // curves depend on the selection and the shown solver
}

void StudioApp::toggleBaseline() {
  view_.mode = view_.mode == ui::ViewMode::Independent ? ui::ViewMode::Bp : ui::ViewMode::Independent;
  viewChanged();
}

void StudioApp::frameFace() {
  if (!doc_) return;
  camera_.frame(doc_->center, doc_->radius);
  markUnsaved();
}

void StudioApp::cameraPreset(bool side) {
  if (side)
    camera_.presetSide();
  else
    camera_.presetFront();
  markUnsaved();
}

void StudioApp::hover(int view, float x, float y) {
  hoverView_ = view;
  hoverX_ = x;
  hoverY_ = y;
}

// --- Marker map ---------------------------------------------------------------------------------------------------

void StudioApp::selectMapMarker(int marker) {
  ui::MapEditState& me = view_.mapEdit;
  if (!doc_ || marker < 0 || marker >= doc_->take.numMarkers()) {
    me.marker = -1;
    me.pickingVertex = false;
    return;
  }
  me.active = true;
  me.marker = marker;
  me.pickingVertex = true;
  model_.statusLine = "marker " + doc_->take.markerNames[marker] +
                      " selected: click the face where it belongs (Esc: " + "keep it where it is)";
}

void StudioApp::mapClick(int view, float x, float y) {
  if (!doc_ || view < 0 || view >= numViews() || view >= static_cast<int>(rects_.size())) return;
  ViewSlot& slot = slots_[view];
  const render::ViewRect& rect = rects_[view];
  ui::MapEditState& me = view_.mapEdit;
  if (!me.pickingVertex || me.marker < 0) {
    int m = pickMarker(slot.markerPositions, camera_, rect.width, rect.height, x, y, 8.0f);
    if (m < 0) m = pickMarker(slot.reconstructed.positions, camera_, rect.width, rect.height, x, y, 8.0f);
    if (m >= 0)
      selectMapMarker(m);
    else
      model_.statusLine = "no marker there: click a marker's disc, or choose one from the Marker map list";
    return;
  }
  const render::Ray ray = camera_.ray(x, y, rect.width, rect.height);
  const MeshHit hit = pickMesh(slot.mesh.positions, doc_->triangles, ray);
  if (!hit.hit) {
    model_.statusLine = "that click missed the face; click the face where " + doc_->take.markerNames[me.marker] +
                        " belongs (Esc: keep it)";
    return;
  }
  me.pickingVertex = false;
  remapMarker(me.marker, hit.vertex);
}

void StudioApp::applyMapChange(const MapChange& change) {
  if (change.error) return error(change.message);
  if (!change.message.empty()) model_.statusLine = change.message;
  if (!change.rebuild) return;
  markUnsaved();
  startRebuild(*change.rebuild);
  updateMapModel();
}

void StudioApp::remapMarker(int marker, int vertex) {
  if (!doc_) return;
  if (loading() && !loader_.rebuilding()) return error("Wait for the document to finish loading.");
  applyMapChange(mapEditor_.remap(*doc_, marker, vertex));
}

void StudioApp::undoMapEdit() {
  if (!doc_ || mapEditor_.history().empty()) return;
  if (loading() && !loader_.rebuilding()) return;
  applyMapChange(mapEditor_.undo(*doc_));
}

void StudioApp::saveMap(const std::string& path) {
  if (!doc_) return error("Nothing to save yet.");
  if (path.empty()) return error("Choose where to save the marker map.");
  if (rebuilding())
    return error(
        "The problem is still being rebuilt for the last correction; save again when the "
        "Marker map panel says it is done (a few seconds).");
  try {
    mapEditor_.save(*doc_, path);
    pendingSource_ = doc_->source;
    markUnsaved();  // the session now refers to the new map file
    recent_.add(path);
    recent_.save();
    model_.recentFiles = recent_.list();
    model_.statusLine = "saved the marker map to " + path;
    updateMapModel();
  } catch (const std::exception& e) {
    error(std::string("Could not save the marker map: ") + e.what());
  }
}

// --- Quitting -----------------------------------------------------------------------------------------------------

void StudioApp::requestQuit() {
  if ((model_.unsaved || mapEditor_.dirty()) && options_.persistent)
    model_.quitPrompt = true;
  else
    quit_ = true;
}

void StudioApp::answerQuit(bool save, bool quit) {
  model_.quitPrompt = false;
  if (save) {
    saveSession("");
    if (model_.unsaved) return;  // saving failed: stay
  }
  if (quit) quit_ = true;
}

void StudioApp::dismissError() {
  model_.errorMessage.clear();
}

}  // namespace blendmap::studio
