#pragma once
// The studio's logic, with no window: the entry point the window and the tests drive. It owns the document (loaded
// and rebuilt off the UI thread), the solve scheduler, the viewports (view_slot.h), playback (playback_clock.h),
// the marker map editor (map_editor.h), sessions, autosave and export, and keeps the plain state the panels edit
// (ViewState, PlaybackState, the parameters, the camera) plus the ui::StudioModel they display (timeline_model.h,
// curves_model.h, hover_inspector.h fill parts of it). It implements ui::Actions, the panels' façade onto all of
// this (studio_actions.cpp). The window code (studio_window.cpp) owns GLFW, ImGui and the GlRenderer, calls
// update() once a frame, draws the panels and then each viewport's content(); tests drive the same object with a
// NullRenderer or none at all.
//
// studio_app.cpp holds the document's life (load, adopt, rebuild), the per-frame update and the sessions;
// studio_actions.cpp the ui::Actions.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/palette/palette.h"
#include "app/studio/document.h"
#include "app/studio/export_job.h"
#include "app/studio/map_editor.h"
#include "app/studio/playback_clock.h"
#include "app/studio/session.h"
#include "app/studio/solve_scheduler.h"
#include "app/studio/view_slot.h"
#include "core/util/json.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "ui/actions.h"
#include "ui/studio_model.h"
#include "ui/ui_state.h"

namespace blendmap::studio {

struct StudioOptions {
  DocumentSource source;          ///< opened at start (the embedded default unless files are given)
  std::string sessionPath;        ///< opened at start instead of `source` when not empty
  core::SolveParams params;       ///< initial parameters
  ui::ViewState view;             ///< initial view
  int frame = 0;                  ///< initial frame
  bool persistent = true;         ///< remember recent files and autosave (off for screenshots and tests)
  std::string configDir;          ///< where recent files and the autosave go (empty: session.h's configDir())
  double autosaveSeconds = 60.0;  ///< autosave period while there are unsaved changes
  SchedulerOptions scheduler;     ///< background solving
  core::RetargetSetup setup;      ///< alignment, graph, cost and blend options of every document
  bool synchronousLoad = false;   ///< load documents on the calling thread (tests)
  /// Map corrections applied once the first document is open (marker name -> vertex), as if clicked; for scripted
  /// screenshots (--remap) and tests.
  std::vector<std::pair<std::string, int>> startupRemaps;
  /// Marker selected in the map mode once the first document is open (--select-marker); empty: none.
  std::string startupMarker;
};

class StudioApp : public ui::Actions {
 public:
  explicit StudioApp(StudioOptions options);
  ~StudioApp() override;

  /// Once per UI frame, before the panels are drawn. `now` is in seconds on a steady clock.
  void update(double now);
  /// Rebuilds what the viewports show if a panel changed it this frame (a slider's re-solved visible frame, a new
  /// colouring), so the change is drawn in the same frame. Cheap when nothing changed.
  void refreshViews();

  // The plain state the panels edit in place.
  ui::ViewState& view() { return view_; }
  ui::PlaybackState& playback() { return clock_.state(); }
  core::SolveParams& editParams() { return editParams_; }
  render::OrbitCamera& camera() { return camera_; }
  const ui::StudioModel& model() const { return model_; }
  ui::StudioModel& model() { return model_; }

  /// Viewports shown: 1, or 2 in the compare view (left BP, right baseline).
  int numViews() const { return view_.mode == ui::ViewMode::Compare ? 2 : 1; }
  /// What viewport `i` draws, and how.
  render::ViewContent content(int i);
  render::DrawStyle style(int i) const;
  const ViewSlot& slot(int i) const { return slots_[i]; }
  /// The viewports' rectangles as last laid out (for hover picking and screenshots).
  /// The metrics strips' rectangles as the UI laid them out (the screenshot sidecar records them).
  void setOverlayRects(std::vector<render::ViewRect> metrics) { metricsRects_ = std::move(metrics); }
  void setViewRects(const std::vector<render::ViewRect>& rects) { rects_ = rects; }
  const std::vector<render::ViewRect>& viewRects() const { return rects_; }

  Document* document() { return doc_.get(); }
  SolveScheduler* scheduler() { return scheduler_.get(); }
  bool loading() const { return loader_.state() == DocumentLoader::State::Running; }
  /// The document is loaded and frames 0..frame are solved causally (with the baseline where it is shown) and
  /// the viewports show them: what a screenshot waits for.
  bool settled() const;
  /// A fatal start-up problem (the document given on the command line failed to load), for headless runs.
  const std::string& startupError() const { return startupError_; }
  bool quitRequested() const { return quit_; }
  /// A PNG of the viewport area was asked for (File ▸ Export ▸ PNG); returns the path once and forgets it.
  std::optional<std::string> takePngRequest();
  void reportPngWritten(const std::string& path, const std::string& error);
  /// Frames drawn per second, measured by the window.
  void setMeasuredFps(double fps) { model_.fps = fps; }
  void setGlInfo(const std::string& s) { model_.glInfo = s; }
  /// For screenshots and tests: projected target markers, legends and metrics of each viewport.
  core::Json describeViews() const;
  /// The session as it would be saved now.
  Session currentSession() const;

  // ui::Actions
  void open(ui::FileKind kind, const std::string& path) override;
  void openDemo() override;
  void saveSession(const std::string& path) override;
  void exportResult(core::SolverKind solver, const std::string& folder) override;
  void exportPng(const std::string& path) override;
  void setParams(const core::SolveParams& params) override;
  void setFrame(int frame) override;
  void togglePlay() override;
  void step(int delta) override;
  void jumpToNextPop() override;
  void viewChanged() override;
  void toggleBaseline() override;
  void frameFace() override;
  void cameraPreset(bool side) override;
  void hover(int view, float x, float y) override;
  void requestQuit() override;
  void answerQuit(bool save, bool quit) override;
  void dismissError() override;
  void mapClick(int view, float x, float y) override;
  void selectMapMarker(int marker) override;
  void remapMarker(int marker, int vertex) override;
  void undoMapEdit() override;
  void saveMap(const std::string& path) override;

  /// The map edits made so far, oldest first (what Undo walks back).
  const std::vector<MapEdit>& mapHistory() const { return mapEditor_.history(); }
  /// The document source with every map edit requested so far (the document in force may still be rebuilding).
  const DocumentSource& requestedSource() const;
  /// Each take marker's vertex with every requested edit.
  std::vector<int> requestedMarkerVertices() const;
  /// A rebuild for an edited map is running or queued.
  bool rebuilding() const { return mapEditor_.rebuilding(); }

 private:
  // studio_app.cpp: the document's life and the per-frame update.
  void startLoad(const DocumentSource& source);
  void startRebuild(const DocumentSource& source);
  void adopt(std::unique_ptr<Document> doc, bool rebuilt = false);
  void pollLoader();
  void applyStartupEdits();
  void applySession(const Session& s);
  void updateSlotGeometryAndMetrics(int view);
  void resolvePoseSetColors();
  void updateModels(double now);
  void updateInspector();
  void updateMapModel();
  void pollExport();
  void autosave(double now);
  ui::SolverView& solverView(const ViewSlot& slot) { return slot.baseline ? model_.independent : model_.bp; }
  // studio_actions.cpp.
  void applyMapChange(const MapChange& change);
  void markUnsaved() { model_.unsaved = true; }
  void error(const std::string& message);

  StudioOptions options_;
  ui::ViewState view_;
  PlaybackClock clock_;
  core::SolveParams params_, editParams_;
  render::OrbitCamera camera_;
  ui::StudioModel model_;
  DocumentSource pendingSource_;  ///< what File ▸ Open is assembling
  std::optional<Session> sessionAfterLoad_;
  DocumentLoader loader_;
  std::unique_ptr<Document> doc_;
  std::unique_ptr<SolveScheduler> scheduler_;
  palette::PoseSetColors palette_;  ///< resolved over the sets both solvers have on the face at the shown frame
  struct OffscreenSets {            ///< the sets of a solver no viewport shows (resolvePoseSetColors)
    const Document* doc = nullptr;
    int frame = -1;
    uint64_t revision = 0;
    std::vector<uint64_t> keys;
  };
  OffscreenSets offscreenSets_[2];
  ViewSlot slots_[2];
  std::vector<render::ViewRect> rects_;
  std::vector<render::ViewRect> metricsRects_;
  MapEditor mapEditor_;
  ExportJob export_;
  std::optional<std::pair<core::SolverKind, std::string>> exportQueued_;
  std::optional<std::string> pngRequest_;
  RecentFiles recent_;
  std::string startupError_;
  bool startup_ = true;
  bool quit_ = false;
  bool startupEditsDone_ = false;
  double now_ = 0.0, lastAutosave_ = 0.0, lastModelUpdate_ = -1.0;
  uint64_t modelRevision_ = 0;
  std::vector<int> pops_;  ///< frames where the shown solver's pose sets pop (N jumps to them)
  int hoverView_ = -1;
  float hoverX_ = 0, hoverY_ = 0;
  uint64_t inspectorKey_ = 0;
};

}  // namespace blendmap::studio
