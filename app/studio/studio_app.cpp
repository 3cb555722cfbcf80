#include "app/studio/studio_app.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/studio/cache_key.h"
#include "app/studio/curves_model.h"
#include "app/studio/face_coloring.h"
#include "app/studio/hover_inspector.h"
#include "app/studio/timeline_model.h"
#include "app/studio/view_description.h"
#include "core/util/error.h"

namespace blendmap::studio {

namespace fs = std::filesystem;

namespace {
std::string withCommas(long n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<size_t>(i), ",");
  return s;
}
}  // namespace

StudioApp::StudioApp(StudioOptions options)
    : options_(std::move(options)),
      recent_(
          options_.persistent
              ? ((options_.configDir.empty() ? fs::path(configDir()) : fs::path(options_.configDir)) / "recent.json")
                    .string()
              : "") {
  view_ = options_.view;
  params_ = editParams_ = options_.params;
  clock_.state().frame = options_.frame;
  model_.recentFiles = recent_.list();
  pendingSource_ = options_.source;
  if (!options_.sessionPath.empty()) {
    open(ui::FileKind::Session, options_.sessionPath);
    if (!doc_ && !loading() && !model_.errorMessage.empty()) {
      startupError_ = model_.errorMessage;
      if (!sessionAfterLoad_) startLoad(DocumentSource{});  // show the embedded default behind the message
    }
  } else {
    startLoad(options_.source);
  }
}

StudioApp::~StudioApp() {
  export_.cancel();
  export_.wait();
  loader_.cancel();
  loader_.wait();
  scheduler_.reset();
}

// --- The document's life ----------------------------------------------------------------------------------------

void StudioApp::startLoad(const DocumentSource& source) {
  pendingSource_ = source;
  mapEditor_.cancelRebuilds();  // a fresh load replaces any rebuild in flight
  if (options_.synchronousLoad) {
    try {
      adopt(loadDocument(source, options_.setup));
    } catch (const std::exception& e) {
      if (startup_) startupError_ = e.what();
      error(std::string("Could not open ") + source.displayName() + ":\n" + e.what());
      sessionAfterLoad_.reset();
    }
    startup_ = false;
    return;
  }
  loader_.start(source, options_.setup);
  model_.loading = true;
  model_.loadProgress = 0.0;
  model_.loadStage = "starting";
}

void StudioApp::startRebuild(const DocumentSource& source) {
  if (!doc_) return;
  if (options_.synchronousLoad) {
    try {
      adopt(rebuildDocument(*doc_, source, options_.setup), true);
    } catch (const std::exception& e) {
      error(std::string("Could not rebuild the problem with the edited marker map:\n") + e.what());
      mapEditor_.dropLastEdit();
    }
    return;
  }
  if (!mapEditor_.beginRebuild(source)) return;  // waits for the running one
  loader_.startRebuild(*doc_, source, options_.setup);
  model_.mapEditor.rebuilding = true;
  model_.mapEditor.rebuildProgress = 0.0;
  model_.mapEditor.rebuildStage = "starting";
}

void StudioApp::adopt(std::unique_ptr<Document> doc, bool rebuilt) {
  export_.cancel();
  export_.wait();
  exportQueued_.reset();
  scheduler_.reset();  // joins the worker, which refers to the old document
  rebuilt = rebuilt && doc_ != nullptr;
  // A rebuild for an edited map keeps the truth (it does not depend on the map), the view, the camera, the frame
  // and the pose-set colours (same rig, same pose sets).
  if (rebuilt) doc->truth = std::move(doc_->truth);
  doc_ = std::move(doc);
  if (!rebuilt) palette_.clear();
  for (ViewSlot& s : slots_) {
    s.builtDoc = nullptr;
    s.builtMapKey = 0;
    if (!rebuilt) resetSlot(s, *doc_);  // a rebuild keeps showing the last mesh until the new solution is drawn
  }
  pendingSource_ = doc_->source;
  model_.hasDocument = true;
  model_.loading = false;
  model_.documentName = doc_->source.displayName();
  model_.poseNames = doc_->rig.poseNames;
  model_.featureNames.clear();
  for (int m : doc_->retargeter->featureMarkers()) model_.featureNames.push_back(doc_->take.markerNames[m]);
  model_.rigInfo = withCommas(doc_->rig.numVertices()) + " vertices, " + std::to_string(doc_->rig.numPoses()) +
                   " poses, " + withCommas(doc_->labels().size()) + " pose sets; " +
                   std::to_string(doc_->take.numMarkers()) + " markers, " + std::to_string(doc_->numFrames()) +
                   " frames at " + std::to_string(static_cast<int>(std::lround(doc_->take.fps))) + " fps" +
                   (doc_->truth.empty() ? "" : "; truth loaded");
  {
    const core::PatchCostModel& costs = doc_->retargeter->costs();
    model_.costScale.scale = core::kCostScaleNames.str(costs.usedScale());
    model_.costScale.sigma2 = costs.usedScale() == core::CostScale::Raw ? 1.0 : costs.sigma2();
    model_.costScale.rigSigma2 = costs.rigSigma2();
    model_.costScale.takeSigma2 = doc_->retargeter->takeSigma2();
  }
  model_.bp = ui::SolverView{};
  model_.independent = ui::SolverView{};
  model_.inspector = ui::InspectorModel{};
  model_.mapEditor = ui::MapEditorModel{};
  pops_.clear();
  modelRevision_ = 0;
  inspectorKey_ = 0;
  ui::PlaybackState& playback = clock_.state();
  if (rebuilt) {
    scheduler_ = std::make_unique<SolveScheduler>(*doc_, options_.scheduler);
    model_.lastVisibleSolveMs = scheduler_->setParams(params_, playback.frame);
    model_.statusLine = "rebuilt for the edited marker map in " + std::to_string(doc_->loadSeconds).substr(0, 4) +
                        " s; re-solving the take";
    return;
  }
  mapEditor_.reset(!doc_->source.mapEdits.empty());  // edits restored from a session are in no map file yet
  view_.mapEdit.marker = -1;
  view_.mapEdit.pickingVertex = false;
  if (!doc_->source.demo) {
    recent_.add(doc_->source.take);
    recent_.save();
    model_.recentFiles = recent_.list();
  }
  bool cameraFromSession = false;
  if (sessionAfterLoad_) {
    applySession(*sessionAfterLoad_);
    cameraFromSession = sessionAfterLoad_->hasCamera;
    sessionAfterLoad_.reset();
    model_.unsaved = false;
  }
  if (view_.errorScale <= 0.0) view_.errorScale = 0.02 * doc_->radius;
  playback.frame = std::clamp(playback.frame, 0, doc_->numFrames() - 1);
  clock_.anchor(now_);
  if (!cameraFromSession) {
    camera_.presetFront();
    camera_.frame(doc_->center, doc_->radius);
  } else {
    camera_.sceneRadius = doc_->radius;
  }
  scheduler_ = std::make_unique<SolveScheduler>(*doc_, options_.scheduler);
  try {
    model_.lastVisibleSolveMs = scheduler_->setParams(params_, playback.frame);
  } catch (const core::Error& e) {
    error(std::string("The parameters were not valid (") + e.what() + "); using the defaults.");
    params_ = editParams_ = core::SolveParams{};
    model_.lastVisibleSolveMs = scheduler_->setParams(params_, playback.frame);
  }
  model_.statusLine = "opened " + model_.documentName + " in " + std::to_string(doc_->loadSeconds).substr(0, 4) + " s";
  applyStartupEdits();
}

void StudioApp::pollLoader() {
  switch (loader_.state()) {
    case DocumentLoader::State::Running:
      if (loader_.rebuilding()) {
        model_.mapEditor.rebuilding = true;
        model_.mapEditor.rebuildProgress = loader_.progress();
        model_.mapEditor.rebuildStage = loader_.stage();
        break;
      }
      model_.loading = true;
      model_.loadProgress = loader_.progress();
      model_.loadStage = loader_.stage();
      break;
    case DocumentLoader::State::Done: {
      const bool rebuilt = loader_.rebuilding();
      auto doc = loader_.take();
      if (rebuilt) {
        // Edited again meanwhile: this result is already out of date.
        if (const std::optional<DocumentSource> next = mapEditor_.rebuildDone())
          startRebuild(*next);
        else if (doc)
          adopt(std::move(doc), true);
        break;
      }
      if (doc) adopt(std::move(doc));
      startup_ = false;
      break;
    }
    case DocumentLoader::State::Failed: {
      const std::string e = loader_.takeError();
      if (loader_.rebuilding()) {
        error("Could not rebuild the problem with the edited marker map:\n" + e +
              "\n\nThe last correction was taken back.");
        if (const std::optional<DocumentSource> next = mapEditor_.rebuildFailed()) startRebuild(*next);
        break;
      }
      model_.loading = false;
      if (startup_) startupError_ = e;
      error("Could not open " + pendingSource_.displayName() + ":\n" + e +
            (doc_ ? "\n\nThe scene that was open stays open." : ""));
      sessionAfterLoad_.reset();
      if (doc_) pendingSource_ = doc_->source;
      startup_ = false;
      break;
    }
    case DocumentLoader::State::Idle:
      model_.loading = false;
      break;
  }
}

void StudioApp::applyStartupEdits() {
  if (startupEditsDone_ || !doc_) return;
  startupEditsDone_ = true;
  for (const auto& [name, vertex] : options_.startupRemaps) {
    const auto& names = doc_->take.markerNames;
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      error("--remap: the take has no marker '" + name + "'");
      continue;
    }
    remapMarker(static_cast<int>(it - names.begin()), vertex);
  }
  if (!options_.startupMarker.empty()) {
    const auto& names = doc_->take.markerNames;
    const auto it = std::find(names.begin(), names.end(), options_.startupMarker);
    if (it == names.end())
      error("--select-marker: the take has no marker '" + options_.startupMarker + "'");
    else
      selectMapMarker(static_cast<int>(it - names.begin()));
    view_.mapEdit.pickingVertex = false;
  }
}

const DocumentSource& StudioApp::requestedSource() const {
  return mapEditor_.requestedSource(doc_.get(), pendingSource_);
}

std::vector<int> StudioApp::requestedMarkerVertices() const {
  if (!doc_) return {};
  return mapEditor_.requestedMarkerVertices(*doc_);
}

// --- Sessions -----------------------------------------------------------------------------------------------------

void StudioApp::applySession(const Session& s) {
  params_ = editParams_ = s.params;
  const ui::MapEditState mapEdit = view_.mapEdit;  // not part of a session
  view_ = s.view;
  view_.mapEdit = mapEdit;
  if (s.hasCamera) camera_ = s.camera;
  ui::PlaybackState& playback = clock_.state();
  playback.frame = s.playback.frame;
  playback.loop = s.playback.loop;
  playback.speed = s.playback.speed > 0 ? s.playback.speed : 1.0;
  playback.playing = false;
  if (doc_) playback.frame = std::clamp(playback.frame, 0, doc_->numFrames() - 1);
}

Session StudioApp::currentSession() const {
  Session s;
  s.source = doc_ ? requestedSource() : pendingSource_;
  s.params = params_;
  s.camera = camera_;
  s.hasCamera = true;
  s.view = view_;
  s.playback = clock_.state();
  s.playback.playing = false;
  return s;
}

void StudioApp::autosave(double now) {
  if (!options_.persistent || !model_.unsaved || now - lastAutosave_ <= options_.autosaveSeconds) return;
  lastAutosave_ = now;
  try {
    const fs::path dir = options_.configDir.empty() ? fs::path(configDir()) : fs::path(options_.configDir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    saveSessionFile(currentSession(), (dir / "autosave.session.json").string());
    model_.statusLine = "autosaved to " + (dir / "autosave.session.json").string();
  } catch (const std::exception& e) {
    model_.statusLine = std::string("autosave failed: ") + e.what();
  }
}

// --- Once a frame -------------------------------------------------------------------------------------------------

void StudioApp::update(double now) {
  now_ = now;
  pollLoader();
  if (!doc_) return;
  clock_.advance(now, doc_->numFrames(), doc_->take.fps);
  refreshViews();
  updateModels(now);
  updateInspector();
  updateMapModel();
  pollExport();
  autosave(now);
}

void StudioApp::refreshViews() {
  if (!doc_) return;
  const bool baselineFirst = view_.mode == ui::ViewMode::Independent;
  if (slots_[0].baseline != baselineFirst) {
    slots_[0].baseline = baselineFirst;
    slots_[0].builtDoc = nullptr;
  }
  if (!slots_[1].baseline) {
    slots_[1].baseline = true;
    slots_[1].builtDoc = nullptr;
  }
  for (int i = 0; i < numViews(); ++i) updateSlotGeometryAndMetrics(i);
  resolvePoseSetColors();
  for (int i = 0; i < numViews(); ++i) {
    ViewSlot& slot = slots_[i];
    if (updateSlotColors(slot, *doc_, view_, clock_.state().frame, palette_)) {
      if (!slot.hasSolution) solverView(slot).legend.clear();
      solverView(slot).key = slot.key;
    }
    const render::ViewRect rect = i < static_cast<int>(rects_.size()) ? rects_[i] : render::ViewRect{0, 0, 800, 600};
    updateSlotLegend(slot, *doc_, camera_, rect, palette_, solverView(slot));
    mapEditor_.updateOverlay(slot, *doc_, view_.mapEdit);
  }
  model_.colorBar = slots_[0].bar;
}

void StudioApp::updateSlotGeometryAndMetrics(int view) {
  if (!doc_ || !scheduler_) return;
  ViewSlot& slot = slots_[view];
  ui::SolverView& sv = solverView(slot);
  if (updateSlotGeometry(slot, *doc_, *scheduler_, clock_.state().frame)) {
    sv.name = slot.baseline ? "independent"
                            : (params_.solver == core::SolverKind::Bp ? "BP" : core::solverName(params_.solver));
    sv.frame = slotFrameMetrics(slot);
  }
}

void StudioApp::resolvePoseSetColors() {
  // Clashes are resolved over the sets both solvers show on the face at this frame, whichever view is open, so a set
  // has one colour in the BP, baseline and compare views, in both panes and both legends. A solver no viewport shows
  // is read from the scheduler (cached per frame and revision). Resolving is cheap: tens of keys.
  const int f = clock_.state().frame;
  std::vector<uint64_t> keys;
  for (int b = 0; b < 2; ++b) {
    const ViewSlot* shown = nullptr;
    for (int i = 0; i < numViews(); ++i)
      if (slots_[i].baseline == (b == 1) && slots_[i].builtFrame == f) shown = &slots_[i];
    if (shown) {
      if (shown->hasSolution) keys.insert(keys.end(), shown->setKeys.begin(), shown->setKeys.end());
      continue;
    }
    OffscreenSets& c = offscreenSets_[b];
    const uint64_t rev = scheduler_->frameRevision(b == 1, f);
    if (c.doc != doc_.get() || c.frame != f || c.revision != rev) {
      SolvedFrame sf;
      c.keys = scheduler_->frame(b == 1, f, sf) ? setsOnFace(*doc_, sf.solution) : std::vector<uint64_t>{};
      c.doc = doc_.get(), c.frame = f, c.revision = rev;
    }
    keys.insert(keys.end(), c.keys.begin(), c.keys.end());
  }
  if (palette_.resolve(std::move(keys)))
    for (ViewSlot& s : slots_) s.builtColoring = 0;
}

void StudioApp::updateModels(double now) {
  if (!doc_ || !scheduler_) return;
  const SchedulerProgress p = scheduler_->progress();
  fillTimelineProgress(p, model_.timeline);
  model_.lastTakeSolveSeconds = p.lastTakeSeconds;
  if (!p.error.empty()) model_.statusLine = p.error;

  const uint64_t rev = scheduler_->revision();
  const bool throttled = p.running && now - lastModelUpdate_ < 0.2;
  if (rev == modelRevision_ || throttled) return;
  modelRevision_ = rev;
  lastModelUpdate_ = now;
  std::vector<SolvedFrame> primary, baseline;
  scheduler_->frames(false, primary);
  scheduler_->frames(true, baseline);
  const bool showBaseline = view_.mode == ui::ViewMode::Independent;
  pops_ = fillTimelineFrames(*doc_, primary, showBaseline ? baseline : primary, model_.timeline,
                             view_.mode == ui::ViewMode::Compare ? &baseline : nullptr);
  model_.bp.take = takeMetrics(*doc_, primary, false);
  model_.independent.take = takeMetrics(*doc_, baseline, true);
  model_.curves = curvesModel(*doc_, view_, model_.featureNames, primary, baseline,
                              params_.solver == core::SolverKind::Bp ? "BP" : core::solverName(params_.solver));
}

void StudioApp::updateInspector() {
  if (!doc_ || hoverView_ < 0 || hoverView_ >= numViews() || hoverView_ >= static_cast<int>(rects_.size())) {
    model_.inspector.valid = false;
    return;
  }
  const ViewSlot& slot = slots_[hoverView_];
  uint64_t key =
      mix(mix(mix(static_cast<uint64_t>(hoverView_) + 7, std::hash<float>()(hoverX_)), std::hash<float>()(hoverY_)),
          mix(slot.builtRevision, static_cast<uint64_t>(slot.builtFrame)));
  key = mix(key, cameraKey(camera_));
  if (key == inspectorKey_) return;
  inspectorKey_ = key;
  inspectAt(*doc_, slot, camera_, rects_[hoverView_], hoverX_, hoverY_, params_, model_.inspector);
}

void StudioApp::updateMapModel() {
  mapEditor_.fillModel(doc_.get(), view_.mapEdit, slots_, numViews(), rects_, camera_, model_.mapEditor);
}

void StudioApp::pollExport() {
  std::string err, folder, notes;
  model_.exporting = export_.running() || exportQueued_.has_value();
  model_.exportProgress = export_.progress();
  if (export_.finished(err, folder, &notes)) {
    model_.exporting = false;
    if (err.empty())
      model_.statusLine = "exported to " + folder + (notes.empty() ? "" : " with " + notes);
    else
      error("Export failed: " + err);
  }
  if (exportQueued_ && !export_.running()) {
    core::TakeSolution sol;
    const bool baseline = exportQueued_->first == core::SolverKind::Independent;
    if (scheduler_->completeSolution(baseline, sol)) {
      export_.start(*doc_->retargeter, std::move(sol), doc_->truth.empty() ? nullptr : &doc_->truth,
                    exportQueued_->second);
      model_.exportText = "exporting " + std::string(baseline ? "the baseline" : "BP") + " to " + exportQueued_->second;
      exportQueued_.reset();
    } else {
      model_.exportText = "export waits for the solve to finish";
    }
  }
}

// --- What the window draws and what screenshots wait for ----------------------------------------------------------

render::ViewContent StudioApp::content(int i) {
  if (!doc_) return render::ViewContent{};
  return slotContent(slots_[i], view_);
}

render::DrawStyle StudioApp::style(int i) const {
  return slotStyle(slots_[i], view_);
}

bool StudioApp::settled() const {
  if (!doc_ || !scheduler_ || loading() || rebuilding()) return false;
  // The timeline and take metrics are refreshed at most five times a second while the worker runs; a screenshot
  // waits until they show what the scheduler has, so the progress text and the timeline agree.
  if (modelRevision_ != scheduler_->revision()) return false;
  const int f = clock_.state().frame;
  if (!scheduler_->solvedThrough(false, f)) return false;
  if (view_.mode != ui::ViewMode::Bp && !scheduler_->solvedThrough(true, f)) return false;
  for (int i = 0; i < numViews(); ++i) {
    const ViewSlot& s = slots_[i];
    if (s.builtDoc != doc_.get() || s.builtFrame != f || s.builtRevision != scheduler_->frameRevision(s.baseline, f))
      return false;
  }
  return true;
}

std::optional<std::string> StudioApp::takePngRequest() {
  auto r = pngRequest_;
  pngRequest_.reset();
  return r;
}

void StudioApp::reportPngWritten(const std::string& path, const std::string& err) {
  if (err.empty())
    model_.statusLine = "wrote " + path;
  else
    error("Could not write the PNG: " + err);
}

core::Json StudioApp::describeViews() const {
  core::Json j = core::Json::object();
  j.set("frame", clock_.state().frame);
  j.set("view", ui::viewModeName(view_.mode));
  j.set("coloring", ui::coloringName(view_.coloring));
  core::Json views = core::Json::array();
  for (int i = 0; i < numViews() && i < static_cast<int>(rects_.size()); ++i) {
    const ViewSlot& s = slots_[i];
    core::Json v = describeView(s, rects_[i], camera_, s.baseline ? model_.independent : model_.bp,
                                s.baseline ? "independent" : core::solverName(params_.solver));
    auto rectJson = [](const render::ViewRect& r) {
      core::Json a = core::Json::array();
      a.push(r.x), a.push(r.y), a.push(r.width), a.push(r.height);
      return a;
    };
    if (i < static_cast<int>(metricsRects_.size())) v.set("metrics", rectJson(metricsRects_[i]));
    // The face's projected bounding box (its moving vertices in front of the camera) in the viewport, window pixels.
    if (doc_ && s.mesh.positions.rows() == doc_->rig.numVertices()) {
      float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
      for (int vtx : doc_->faceVertices) {
        Eigen::Vector3f px;
        if (!camera_.project(s.mesh.positions.row(vtx).transpose(), rects_[i].width, rects_[i].height, px)) continue;
        x0 = std::min(x0, px.x()), x1 = std::max(x1, px.x()), y0 = std::min(y0, px.y()), y1 = std::max(y1, px.y());
      }
      const render::ViewRect& r = rects_[i];
      // Clipped to the viewport: what of the face is drawn (a part past the viewport's edge is not drawn at all).
      x0 = std::max(x0, 0.0f), y0 = std::max(y0, 0.0f);
      x1 = std::min(x1, static_cast<float>(r.width)), y1 = std::min(y1, static_cast<float>(r.height));
      if (x0 <= x1 && y0 <= y1) {
        v.set("face_box", rectJson({r.x + int(std::floor(x0)), r.y + int(std::floor(y0)), int(std::ceil(x1 - x0)),
                                    int(std::ceil(y1 - y0))}));
      }
    }
    // The map overlay: the selected marker's target and the last correction's old and new vertex, on screen.
    if (view_.mapEdit.active && doc_)
      v.set("map", describeMapOverlay(s, rects_[i], camera_, *doc_, view_.mapEdit.marker, mapEditor_.shown()));
    views.push(v);
  }
  j.set("views", views);
  return j;
}

}  // namespace blendmap::studio
