#include "app/studio/studio_app.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <unordered_set>

#include "app/studio/face_coloring.h"
#include "app/studio/inspector.h"
#include "app/studio/picking.h"
#include "app/studio/visibility.h"
#include "core/formats/marker_map_edit.h"
#include "core/metrics/metrics.h"
#include "core/util/error.h"

namespace blendmap::studio {

namespace fs = std::filesystem;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

render::Points3f toFloat(const Eigen::MatrixXd& m) {
  return m.cast<float>();
}

uint64_t mix(uint64_t h, uint64_t v) {
  return (h ^ (v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2)));
}

// Every field of the camera, so a change of any one (and not some weighted sum of them) invalidates what depends on
// the view: the inspector's pick, the legend's visible vertices.
uint64_t cameraKey(const render::OrbitCamera& c) {
  uint64_t h = 0;
  for (float v : {c.yaw, c.pitch, c.distance, c.fovY, c.target.x(), c.target.y(), c.target.z()})
    h = mix(h, std::hash<float>()(v));
  return h;
}

std::string fileName(const std::string& p) {
  return fs::path(p).filename().string();
}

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
  playback_.frame = options_.frame;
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

void StudioApp::error(const std::string& message) {
  if (!model_.errorMessage.empty()) model_.errorMessage += "\n\n";
  model_.errorMessage += message;
  model_.statusLine = message.substr(0, message.find('\n'));
}

void StudioApp::startLoad(const DocumentSource& source) {
  pendingSource_ = source;
  rebuildRunning_ = false;  // a fresh load replaces any rebuild in flight
  rebuildQueued_.reset();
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
    if (rebuilt) continue;  // keep showing the last mesh until the new solution is drawn
    s.mesh.triangles = doc_->triangles;
    s.mesh.edges = doc_->edges;
    s.mesh.setPositions(toFloat(doc_->rig.neutral));
    s.mesh.setColors(render::Points3f::Constant(doc_->rig.numVertices(), 3, 0.7f));
    s.mesh.dirty = render::kDirtyAll;
    s.hasSolution = false;
    s.targets.positions.resize(0, 3);
    s.reconstructed.positions.resize(0, 3);
    s.errors.positions.resize(0, 3);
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
  model_.bp = ui::SolverView{};
  model_.independent = ui::SolverView{};
  model_.inspector = ui::InspectorModel{};
  model_.mapEditor = ui::MapEditorModel{};
  pops_.clear();
  modelRevision_ = 0;
  inspectorKey_ = 0;
  if (rebuilt) {
    scheduler_ = std::make_unique<SolveScheduler>(*doc_, options_.scheduler);
    model_.lastVisibleSolveMs = scheduler_->setParams(params_, playback_.frame);
    model_.statusLine = "rebuilt for the edited marker map in " + std::to_string(doc_->loadSeconds).substr(0, 4) +
                        " s; re-solving the take";
    return;
  }
  mapUndo_.clear();
  mapShown_ = MapEdit{};
  mapDirty_ = !doc_->source.mapEdits.empty();  // edits restored from a session are in no map file yet
  view_.mapEdit.marker = -1;
  view_.mapEdit.pickingVertex = false;
  if (!doc_->source.demo) {
    recent_.add(doc_->source.take);
    recent_.save();
    model_.recentFiles = recent_.list();
  }
  bool cameraFromSession = false;
  if (sessionAfterLoad_) {
    applySession(*sessionAfterLoad_, false);
    cameraFromSession = sessionAfterLoad_->hasCamera;
    sessionAfterLoad_.reset();
    model_.unsaved = false;
  }
  if (view_.errorScale <= 0.0) view_.errorScale = 0.02 * doc_->radius;
  playback_.frame = std::clamp(playback_.frame, 0, doc_->numFrames() - 1);
  playAnchorFrame_ = playback_.frame;
  playAnchorTime_ = now_;
  if (!cameraFromSession) {
    camera_.presetFront();
    camera_.frame(doc_->center, doc_->radius);
  } else {
    camera_.sceneRadius = doc_->radius;
  }
  scheduler_ = std::make_unique<SolveScheduler>(*doc_, options_.scheduler);
  try {
    model_.lastVisibleSolveMs = scheduler_->setParams(params_, playback_.frame);
  } catch (const core::Error& e) {
    error(std::string("The parameters were not valid (") + e.what() + "); using the defaults.");
    params_ = editParams_ = core::SolveParams{};
    model_.lastVisibleSolveMs = scheduler_->setParams(params_, playback_.frame);
  }
  model_.statusLine = "opened " + model_.documentName + " in " + std::to_string(doc_->loadSeconds).substr(0, 4) + " s";
  applyStartupEdits();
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

void StudioApp::applySession(const Session& s, bool includeDocument) {
  (void)includeDocument;
  params_ = editParams_ = s.params;
  const ui::MapEditState mapEdit = view_.mapEdit;  // not part of a session
  view_ = s.view;
  view_.mapEdit = mapEdit;
  if (s.hasCamera) camera_ = s.camera;
  playback_.frame = s.playback.frame;
  playback_.loop = s.playback.loop;
  playback_.speed = s.playback.speed > 0 ? s.playback.speed : 1.0;
  playback_.playing = false;
  if (doc_) playback_.frame = std::clamp(playback_.frame, 0, doc_->numFrames() - 1);
}

uint64_t StudioApp::coloringKey() const {
  uint64_t h = static_cast<uint64_t>(view_.coloring.kind) + 1;
  h = mix(h, std::hash<std::string>()(view_.coloring.pose));
  h = mix(h, std::hash<double>()(view_.errorScale));
  return h;
}

void StudioApp::updateSlot(ViewSlot& slot) {
  if (!doc_ || !scheduler_) return;
  const core::Retargeter& r = *doc_->retargeter;
  const int f = playback_.frame;
  const uint64_t rev = scheduler_->frameRevision(slot.baseline, f);
  const bool geometry = slot.builtDoc != doc_.get() || slot.builtFrame != f || slot.builtRevision != rev;
  if (geometry) {
    SolvedFrame sf;
    slot.hasSolution = scheduler_->frame(slot.baseline, f, sf);
    render::Points3f positions;
    if (slot.hasSolution) {
      slot.current = sf;
      positions = toFloat(r.blendFrame(sf.solution));
      SolvedFrame prev;
      slot.previous = (f > 0 && scheduler_->frame(slot.baseline, f - 1, prev)) ? prev.solution : core::FrameSolution{};
    } else {
      slot.current = SolvedFrame{};
      slot.previous = core::FrameSolution{};
      positions = toFloat(doc_->rig.neutral);
    }
    slot.mesh.setPositions(positions);
    const Eigen::MatrixXd targets = r.targetPositions(f);
    slot.markerPositions = toFloat(targets);
    const int nm = static_cast<int>(targets.rows());
    std::vector<int> present;
    for (int m = 0; m < nm; ++m)
      if (std::isfinite(targets(m, 0))) present.push_back(m);
    const int np = static_cast<int>(present.size());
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
    slot.builtDoc = doc_.get();
    slot.builtFrame = f;
    slot.builtRevision = rev;
    slot.builtColoring = 0;
    ui::SolverView& sv = slot.baseline ? model_.independent : model_.bp;
    sv.name = slot.baseline ? "independent"
                            : (params_.solver == core::SolverKind::Bp ? "BP" : core::solverName(params_.solver));
    sv.frame = ui::FrameMetrics{};
    if (slot.hasSolution) {
      const FrameStats& st = slot.current.stats;
      sv.frame.valid = true;
      sv.frame.stale = slot.current.status != ui::FrameStatus::Solved;
      sv.frame.energy = st.energy;
      sv.frame.markerRms = st.markerRms();
      sv.frame.denseRms = st.denseRms();
      sv.frame.flips = st.flips;
      sv.frame.poseSets = st.poseSets;
      sv.frame.poses = st.poses;
    }
  }
  const uint64_t ck = coloringKey();
  if (slot.builtColoring != ck) {
    ui::SolverView& sv = slot.baseline ? model_.independent : model_.bp;
    if (slot.hasSolution) {
      ColoringInputs in;
      in.doc = doc_.get();
      in.solution = &slot.current.solution;
      in.previous = slot.previous.solved ? &slot.previous : nullptr;
      in.stats = &slot.current.stats;
      in.mesh = &slot.mesh.positions;
      in.frame = f;
      in.errorScale = view_.errorScale;
      ColoringResult c = colorFace(in, view_.coloring, palette_);
      slot.mesh.setColors(c.colors);
      slot.bar = c.bar;
      slot.categorical = c.categorical;
    } else {
      slot.mesh.setColors(render::Points3f::Constant(doc_->rig.numVertices(), 3, 0.7f));
      slot.bar = ui::ColorBar{};
      slot.categorical = false;
      sv.legend.clear();
    }
    slot.builtLegendKey = 0;
    const int np = static_cast<int>(slot.targets.positions.rows());
    for (int k = 0; k < np; ++k) {
      const float e = (slot.errors.positions.row(2 * k + 1) - slot.errors.positions.row(2 * k)).norm();
      const Eigen::Vector3f c = errorRamp(static_cast<float>(e / std::max(view_.errorScale, 1e-12)));
      slot.errors.colors.row(2 * k) = c.transpose();
      slot.errors.colors.row(2 * k + 1) = c.transpose();
    }
    slot.errors.dirty |= render::kDirtyColors;
    slot.builtColoring = ck;
    model_.colorBar = slot.bar;
  }
}

void StudioApp::fillTake(bool baseline, const std::vector<SolvedFrame>& frames, ui::SolverView& out) {
  ui::TakeMetricsModel t;
  t.totalFrames = static_cast<int>(frames.size());
  std::vector<std::vector<int>> labels;
  double mSq = 0, dSq = 0, nSq = 0;
  long mN = 0, dN = 0;
  for (const SolvedFrame& fr : frames) {
    if (!fr.solution.solved) break;
    labels.push_back(fr.solution.weights.labels);
    if (fr.status == ui::FrameStatus::Solved || baseline) ++t.solvedFrames;
    mSq += fr.stats.markerSq;
    mN += fr.stats.markerCount;
    dSq += fr.stats.denseSq;
    nSq += fr.stats.nothingSq;
    dN += fr.stats.denseCount;
  }
  if (!labels.empty()) {
    core::TakeMetrics m;
    core::labelMetrics(labels, doc_->retargeter->graph(), doc_->labels(), m);
    t.labelFlips = std::isfinite(m.labelFlips) ? m.labelFlips : 0.0;
    t.edgeDiscontinuity = m.edgeDiscontinuity;
    t.posesPerFrame = m.posesPerFrame;
  }
  t.markerRms = mN ? std::sqrt(mSq / mN) : 0.0;
  if (dN) {
    t.denseRms = std::sqrt(dSq / dN);
    t.denseRmsDoNothing = std::sqrt(nSq / dN);
  }
  out.take = t;
}

void StudioApp::updateModels(double now) {
  if (!doc_ || !scheduler_) return;
  const SchedulerProgress p = scheduler_->progress();
  ui::TimelineModel& tl = model_.timeline;
  tl.solving = p.running;
  tl.progress = p.total > 0 ? static_cast<double>(p.done) / p.total : 0.0;
  tl.etaSeconds = p.etaSeconds;
  tl.progressText = p.running ? (p.phase.empty() ? std::string("queued") : p.phase) + ": " + std::to_string(p.done) +
                                    "/" + std::to_string(p.total) + " frames"
                              : "all frames solved";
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
  const int nf = doc_->numFrames();
  tl.numFrames = nf;
  tl.fps = doc_->take.fps;
  tl.frameNumbers = doc_->take.frameNumbers;
  tl.status.resize(nf);
  for (int f = 0; f < nf; ++f) tl.status[f] = primary[f].solution.solved ? primary[f].status : ui::FrameStatus::Stale;
  for (int f = 0; f < nf; ++f)
    if (primary[f].status == ui::FrameStatus::InProgress) tl.status[f] = ui::FrameStatus::InProgress;
  const bool showBaseline = view_.mode == ui::ViewMode::Independent;
  const std::vector<SolvedFrame>& shown = showBaseline ? baseline : primary;
  tl.energy.assign(nf, kNaN);
  tl.flips.assign(nf, kNaN);
  tl.error.assign(nf, kNaN);
  pops_.clear();
  const int popThreshold = std::max(1, static_cast<int>(std::ceil(0.05 * doc_->numFeatures())));
  for (int f = 0; f < nf; ++f) {
    if (!shown[f].solution.solved) continue;
    tl.energy[f] = static_cast<float>(shown[f].stats.energy);
    tl.flips[f] = static_cast<float>(shown[f].stats.flips);
    tl.error[f] = static_cast<float>(shown[f].stats.markerRms());
    if (f > 0 && shown[f].stats.flips >= popThreshold) pops_.push_back(f);
  }
  tl.pops = pops_;
  fillTake(false, primary, model_.bp);
  fillTake(true, baseline, model_.independent);

  // Curves.
  ui::CurvesModel c;
  const int P = doc_->rig.numPoses();
  auto seriesColor = [](int k) {
    const Eigen::Vector3f v = PoseSetPalette::paletteColor(k);
    return ui::Rgb{v.x(), v.y(), v.z()};
  };
  const core::LabelSet& labels = doc_->labels();
  if (view_.selectedFeature >= 0 && view_.selectedFeature < doc_->numFeatures()) {
    const int i = view_.selectedFeature;
    c.title = "weights of feature " + model_.featureNames[i] + " (" + (showBaseline ? "independent" : "BP") + ")";
    std::vector<float> peak(P, 0.0f);
    for (const SolvedFrame& fr : shown)
      if (fr.solution.solved) {
        const int l = fr.solution.weights.labels[i];
        peak[labels.poseA(l)] = std::max(peak[labels.poseA(l)], fr.solution.weights.wa[i] + 1e-6f);
        peak[labels.poseB(l)] = std::max(peak[labels.poseB(l)], fr.solution.weights.wb[i] + 1e-6f);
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
        if (!fs.solved) continue;
        const int l = fs.weights.labels[i];
        s[f] = labels.poseA(l) == p ? fs.weights.wa[i] : (labels.poseB(l) == p ? fs.weights.wb[i] : 0.0f);
      }
      c.names.push_back(doc_->rig.poseNames[p]);
      c.colors.push_back(seriesColor(static_cast<int>(k)));
      c.series.push_back(std::move(s));
    }
  } else {
    std::vector<int> poses;
    if (view_.selectedPose >= 0 && view_.selectedPose < P) {
      poses.push_back(view_.selectedPose);
      c.title = "mean weight of " + doc_->rig.poseNames[view_.selectedPose] + " over the face: BP and baseline";
    } else {
      std::vector<float> peak(P, 0.0f);
      for (const SolvedFrame& fr : primary)
        if (fr.solution.solved && fr.stats.meanWeights.size() == P)
          for (int p = 0; p < P; ++p) peak[p] = std::max(peak[p], fr.stats.meanWeights[p]);
      for (int p = 0; p < P; ++p)
        if (peak[p] > 0) poses.push_back(p);
      std::sort(poses.begin(), poses.end(), [&](int a, int b) { return peak[a] > peak[b]; });
      if (poses.size() > 6) poses.resize(6);
      c.title = "mean pose weights over the face (BP), the six largest";
    }
    for (size_t k = 0; k < poses.size(); ++k) {
      const int p = poses[k];
      for (int which = 0; which < (poses.size() == 1 ? 2 : 1); ++which) {
        const std::vector<SolvedFrame>& src = which == 0 ? primary : baseline;
        std::vector<float> s(nf, kNaN);
        for (int f = 0; f < nf; ++f)
          if (src[f].solution.solved && src[f].stats.meanWeights.size() == P) s[f] = src[f].stats.meanWeights[p];
        c.names.push_back(doc_->rig.poseNames[p] + (poses.size() == 1 ? (which ? " (baseline)" : " (BP)") : ""));
        c.colors.push_back(seriesColor(static_cast<int>(k + which)));
        c.series.push_back(std::move(s));
      }
    }
  }
  model_.curves = std::move(c);
}

void StudioApp::updateInspector() {
  if (!doc_ || hoverView_ < 0 || hoverView_ >= numViews() || hoverView_ >= static_cast<int>(rects_.size())) {
    model_.inspector.valid = false;
    return;
  }
  ViewSlot& slot = slots_[hoverView_];
  uint64_t key =
      mix(mix(mix(static_cast<uint64_t>(hoverView_) + 7, std::hash<float>()(hoverX_)), std::hash<float>()(hoverY_)),
          mix(slot.builtRevision, static_cast<uint64_t>(slot.builtFrame)));
  key = mix(key, cameraKey(camera_));
  if (key == inspectorKey_) return;
  inspectorKey_ = key;
  const render::ViewRect& rect = rects_[hoverView_];
  if (!slot.hasSolution) {
    model_.inspector.valid = false;
    return;
  }
  const core::Retargeter& r = *doc_->retargeter;
  int feature = -1;
  std::string what;
  const int marker = pickMarker(slot.markerPositions, camera_, rect.width, rect.height, hoverX_, hoverY_, 7.0f);
  if (marker >= 0) {
    what = "marker " + doc_->take.markerNames[marker];
    const auto& fm = r.featureMarkers();
    auto it = std::find(fm.begin(), fm.end(), marker);
    if (it != fm.end())
      feature = static_cast<int>(it - fm.begin());
    else
      what += " (held out: not a feature)";
  } else {
    const render::Ray ray = camera_.ray(hoverX_, hoverY_, rect.width, rect.height);
    const MeshHit hit = pickMesh(slot.mesh.positions, doc_->triangles, ray);
    if (!hit.hit) {
      model_.inspector.valid = false;
      return;
    }
    what = "vertex " + std::to_string(hit.vertex);
    feature = doc_->owner[hit.vertex];
  }
  core::SolveParams p = params_;
  if (slot.baseline) p.solver = core::SolverKind::Independent;
  model_.inspector = inspectFeature(*doc_, slot.builtFrame, slot.current.solution,
                                    slot.previous.solved ? &slot.previous : nullptr, p, feature, &slot.current.stats);
  model_.inspector.what = what;
  model_.inspector.solver = slot.baseline ? "independent" : core::solverName(params_.solver);
  if (feature < 0) model_.inspector.valid = marker >= 0;
}

void StudioApp::update(double now) {
  now_ = now;
  // Documents.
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
        rebuildRunning_ = false;
        if (rebuildQueued_) {
          // Edited again meanwhile: this result is already out of date.
          const DocumentSource next = *rebuildQueued_;
          rebuildQueued_.reset();
          startRebuild(next);
        } else if (doc) {
          adopt(std::move(doc), true);
        }
        break;
      }
      if (doc) adopt(std::move(doc));
      startup_ = false;
      break;
    }
    case DocumentLoader::State::Failed: {
      const std::string e = loader_.takeError();
      if (loader_.rebuilding()) {
        rebuildRunning_ = false;
        error("Could not rebuild the problem with the edited marker map:\n" + e +
              "\n\nThe last correction was taken back.");
        if (!mapUndo_.empty()) mapUndo_.pop_back();
        mapShown_ = MapEdit{};
        if (rebuildQueued_) {
          const DocumentSource next = *rebuildQueued_;
          rebuildQueued_.reset();
          startRebuild(next);
        }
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
  if (!doc_) return;

  // Playback: the frame follows the clock, so slow frames drop frames instead of lagging.
  const int nf = doc_->numFrames();
  if (playback_.playing) {
    const double fps = doc_->take.fps * std::max(0.05, playback_.speed);
    int f = playAnchorFrame_ + static_cast<int>(std::floor((now - playAnchorTime_) * fps));
    if (f >= nf) {
      if (playback_.loop) {
        f %= nf;
        playAnchorFrame_ = f;
        playAnchorTime_ = now;
      } else {
        f = nf - 1;
        playback_.playing = false;
      }
    }
    playback_.frame = f;
  }
  playback_.frame = std::clamp(playback_.frame, 0, nf - 1);

  refreshViews();
  updateModels(now);
  updateInspector();
  updateMapModel();

  // Export.
  std::string err, folder;
  model_.exporting = export_.running() || exportQueued_.has_value();
  model_.exportProgress = export_.progress();
  if (export_.finished(err, folder)) {
    model_.exporting = false;
    if (err.empty())
      model_.statusLine = "exported to " + folder;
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

  // Autosave.
  if (options_.persistent && model_.unsaved && now - lastAutosave_ > options_.autosaveSeconds) {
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
  for (int i = 0; i < numViews(); ++i) {
    updateSlot(slots_[i]);
    updateLegend(i);
    updateMapSlot(slots_[i]);
  }
  model_.colorBar = slots_[0].bar;
}

render::ViewContent StudioApp::content(int i) {
  render::ViewContent c;
  ViewSlot& s = slots_[i];
  if (!doc_) return c;
  c.mesh = &s.mesh;
  if (view_.layers.errors) c.lines.push_back(&s.errors);
  if (view_.layers.reconstructed) c.points.push_back(&s.reconstructed);
  if (view_.layers.targets) c.points.push_back(&s.targets);
  if (view_.mapEdit.active) {
    c.lines.push_back(&s.mapLines);
    c.points.push_back(&s.mapHalo);
    c.points.push_back(&s.mapPoints);
  }
  return c;
}

render::DrawStyle StudioApp::style(int i) const {
  render::DrawStyle st;
  st.showMesh = view_.layers.mesh;
  st.wireframe = view_.layers.wireframe;
  st.lit = view_.layers.lit;
  st.categorical = slots_[i].categorical;
  return st;
}

bool StudioApp::settled() const {
  if (!doc_ || !scheduler_ || loading() || rebuilding()) return false;
  // The timeline and take metrics are refreshed at most five times a second while the worker runs; a screenshot
  // waits until they show what the scheduler has, so the progress text and the timeline agree.
  if (modelRevision_ != scheduler_->revision()) return false;
  const int f = playback_.frame;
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
  j.set("frame", playback_.frame);
  j.set("view", ui::viewModeName(view_.mode));
  j.set("coloring", ui::coloringName(view_.coloring));
  core::Json views = core::Json::array();
  for (int i = 0; i < numViews() && i < static_cast<int>(rects_.size()); ++i) {
    const ViewSlot& s = slots_[i];
    const render::ViewRect& r = rects_[i];
    core::Json v = core::Json::object();
    v.set("solver", s.baseline ? "independent" : core::solverName(params_.solver));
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
      if (!camera_.project(s.markerPositions.row(m).transpose(), r.width, r.height, px)) continue;
      if (px.x() < 0 || px.y() < 0 || px.x() >= r.width || px.y() >= r.height) continue;
      core::Json p = core::Json::array();
      p.push(static_cast<double>(r.x + px.x()));
      p.push(static_cast<double>(r.y + px.y()));
      markers.push(p);
    }
    v.set("markers", markers);
    const ui::SolverView& sv = s.baseline ? model_.independent : model_.bp;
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
    v.set("pose_sets", static_cast<int>(sv.legend.size()));
    v.set("pose_sets_on_face", sv.legendScope.setsOnFace);
    v.set("visible_face_share", sv.legendScope.visibleShare);
    v.set("frame_flips", sv.frame.flips);
    v.set("frame_marker_rms", sv.frame.markerRms);
    v.set("take_label_flips", sv.take.labelFlips);
    if (view_.mapEdit.active && doc_) {
      // The map overlay: the selected marker's target and the last correction's old and new vertex, on screen.
      core::Json mj = core::Json::object();
      auto put = [&](const char* key, const Eigen::Vector3f& p) {
        Eigen::Vector3f px;
        if (!std::isfinite(p.x()) || !camera_.project(p, r.width, r.height, px)) return;
        core::Json a = core::Json::array();
        a.push(static_cast<double>(r.x + px.x()));
        a.push(static_cast<double>(r.y + px.y()));
        mj.set(key, a);
      };
      const int sel = view_.mapEdit.marker, nv = static_cast<int>(s.mesh.positions.rows());
      if (sel >= 0 && sel < s.markerPositions.rows()) {
        mj.set("selected", doc_->take.markerNames[sel]);
        put("selected_target", s.markerPositions.row(sel).transpose());
      }
      if (mapShown_.marker >= 0 && mapShown_.from >= 0 && mapShown_.to >= 0 && mapShown_.from < nv &&
          mapShown_.to < nv) {
        mj.set("edited", doc_->take.markerNames[mapShown_.marker]);
        put("old_vertex", s.mesh.positions.row(mapShown_.from).transpose());
        put("new_vertex", s.mesh.positions.row(mapShown_.to).transpose());
      }
      v.set("map", mj);
    }
    views.push(v);
  }
  j.set("views", views);
  return j;
}

Session StudioApp::currentSession() const {
  Session s;
  s.source = doc_ ? requestedSource() : pendingSource_;
  s.params = params_;
  s.camera = camera_;
  s.hasCamera = true;
  s.view = view_;
  s.playback = playback_;
  s.playback.playing = false;
  return s;
}

// --- ui::Actions ------------------------------------------------------------------------------------------------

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
          applySession(session, false);
          if (doc_ && scheduler_) setParams(params_);
          std::string list;
          for (const auto& m : missing) list += "  " + m + "\n";
          error("The session " + fileName(path) + " refers to files that are not there (moved or deleted):\n" + list +
                "\nIts parameters, camera and view were applied to the scene that is open (" +
                (doc_ ? doc_->source.displayName() : std::string("none yet")) +
                "). Open the files from their new place with File > Open, then save the session again (Ctrl+S).");
          model_.unsaved = true;
        } else if (doc_ && session.source == doc_->source) {
          applySession(session, false);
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

void StudioApp::setParams(const core::SolveParams& params) {
  if (!doc_ || !scheduler_) {
    params_ = editParams_ = params;
    return;
  }
  try {
    model_.lastVisibleSolveMs = scheduler_->setParams(params, playback_.frame);
    params_ = editParams_ = params;
    markUnsaved();
  } catch (const std::exception& e) {
    editParams_ = params_;
    error(e.what());
  }
}

void StudioApp::setFrame(int frame) {
  if (!doc_) return;
  playback_.frame = std::clamp(frame, 0, doc_->numFrames() - 1);
  playAnchorFrame_ = playback_.frame;
  playAnchorTime_ = now_;
}

void StudioApp::togglePlay() {
  if (!doc_) return;
  playback_.playing = !playback_.playing;
  if (playback_.playing && playback_.frame >= doc_->numFrames() - 1 && !playback_.loop) playback_.frame = 0;
  playAnchorFrame_ = playback_.frame;
  playAnchorTime_ = now_;
}

void StudioApp::step(int delta) {
  if (!doc_) return;
  playback_.playing = false;
  const int nf = doc_->numFrames();
  int f = playback_.frame + delta;
  if (playback_.loop) f = ((f % nf) + nf) % nf;
  setFrame(f);
}

void StudioApp::jumpToNextPop() {
  if (!doc_) return;
  auto it = std::upper_bound(pops_.begin(), pops_.end(), playback_.frame);
  if (it == pops_.end()) it = pops_.begin();
  if (it == pops_.end()) {
    model_.statusLine = "no label pops among the solved frames";
    return;
  }
  playback_.playing = false;
  setFrame(*it);
}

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

void StudioApp::requestQuit() {
  if ((model_.unsaved || mapDirty_) && options_.persistent)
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

void StudioApp::updateLegend(int view) {
  ViewSlot& slot = slots_[view];
  ui::SolverView& sv = slot.baseline ? model_.independent : model_.bp;
  if (!doc_ || !slot.hasSolution) {
    sv.legend.clear();
    sv.legendScope = ui::LegendScope{};
    return;
  }
  const render::ViewRect rect =
      view < static_cast<int>(rects_.size()) ? rects_[view] : render::ViewRect{0, 0, 800, 600};
  uint64_t key = mix(mix(slot.builtRevision + 1, static_cast<uint64_t>(slot.builtFrame + 1)),
                     mix(reinterpret_cast<uintptr_t>(doc_.get()), slot.builtColoring));
  key = mix(key,
            mix(static_cast<uint64_t>(rect.width) * 65536u + static_cast<uint64_t>(rect.height), cameraKey(camera_)));
  if (key == slot.builtLegendKey) return;
  slot.builtLegendKey = key;
  const auto t0 = std::chrono::steady_clock::now();
  slot.visible = visibleVertices(slot.mesh.positions, slot.mesh.normals, doc_->triangles, camera_, rect.width,
                                 rect.height, &doc_->isFace);
  slot.visibilityMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  sv.legend = poseSetLegend(*doc_, slot.current.solution, palette_, &slot.visible, &sv.legendScope);
}

// --- Marker map editing ---------------------------------------------------------------------------------------

const DocumentSource& StudioApp::requestedSource() const {
  if (rebuildQueued_) return *rebuildQueued_;
  if (rebuildRunning_) return rebuildSource_;
  return doc_ ? doc_->source : pendingSource_;
}

std::vector<int> StudioApp::requestedMarkerVertices() const {
  if (!doc_) return {};
  return editedMarkerVertices(doc_->take, doc_->fileMarkerVertices, requestedSource().mapEdits);
}

bool StudioApp::rebuilding() const {
  return rebuildRunning_ || rebuildQueued_.has_value();
}

void StudioApp::startRebuild(const DocumentSource& source) {
  if (!doc_) return;
  if (options_.synchronousLoad) {
    try {
      adopt(rebuildDocument(*doc_, source, options_.setup), true);
    } catch (const std::exception& e) {
      error(std::string("Could not rebuild the problem with the edited marker map:\n") + e.what());
      if (!mapUndo_.empty()) mapUndo_.pop_back();
    }
    return;
  }
  if (rebuildRunning_) {
    rebuildQueued_ = source;  // started when the running one ends (joining it here could block the UI)
    return;
  }
  rebuildSource_ = source;
  rebuildRunning_ = true;
  loader_.startRebuild(*doc_, source, options_.setup);
  model_.mapEditor.rebuilding = true;
  model_.mapEditor.rebuildProgress = 0.0;
  model_.mapEditor.rebuildStage = "starting";
}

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

void StudioApp::remapMarker(int marker, int vertex) {
  if (!doc_) return;
  if (loading() && !loader_.rebuilding()) return error("Wait for the document to finish loading.");
  if (marker < 0 || marker >= doc_->take.numMarkers()) return error("No such marker.");
  if (vertex < 0 || vertex >= doc_->rig.numVertices())
    return error("Vertex " + std::to_string(vertex) + " is outside the rig (0.." +
                 std::to_string(doc_->rig.numVertices() - 1) + ").");
  const std::vector<int> current = requestedMarkerVertices();
  const std::string& name = doc_->take.markerNames[marker];
  if (current[marker] == vertex) {
    model_.statusLine = name + " is already on vertex " + std::to_string(vertex);
    return;
  }
  DocumentSource s = requestedSource();
  setMapOverride(s.mapEdits, name, vertex, doc_->fileMarkerVertices[marker]);
  mapUndo_.push_back(MapEdit{marker, current[marker], vertex});
  mapShown_ = mapUndo_.back();
  mapDirty_ = true;
  markUnsaved();
  model_.statusLine = name + ": vertex " + std::to_string(current[marker]) + " -> " + std::to_string(vertex) +
                      (doc_->isFace[vertex] ? ""
                                            : " (no pose moves that vertex: the marker will tell the solver "
                                              "nothing there)") +
                      "; rebuilding";
  startRebuild(s);
  updateMapModel();
}

void StudioApp::undoMapEdit() {
  if (!doc_ || mapUndo_.empty()) return;
  if (loading() && !loader_.rebuilding()) return;
  const MapEdit e = mapUndo_.back();
  mapUndo_.pop_back();
  DocumentSource s = requestedSource();
  const std::string& name = doc_->take.markerNames[e.marker];
  setMapOverride(s.mapEdits, name, e.from, doc_->fileMarkerVertices[e.marker]);
  mapShown_ = MapEdit{e.marker, e.to, e.from};
  mapDirty_ = true;
  markUnsaved();
  model_.statusLine = "undid " + name + " " + std::to_string(e.from) + " -> " + std::to_string(e.to) + "; rebuilding";
  startRebuild(s);
  updateMapModel();
}

void StudioApp::saveMap(const std::string& path) {
  if (!doc_) return error("Nothing to save yet.");
  if (path.empty()) return error("Choose where to save the marker map.");
  if (rebuilding())
    return error(
        "The problem is still being rebuilt for the last correction; save again when the "
        "Marker map panel says it is done (a few seconds).");
  const std::vector<int> vertices = requestedMarkerVertices();
  try {
    const core::MarkerMap map = mapToSave(*doc_, vertices);
    int moved = 0;
    for (size_t m = 0; m < vertices.size(); ++m) moved += vertices[m] != doc_->fileMarkerVertices[m];
    const std::string from =
        doc_->source.demo ? std::string("the embedded default")
                          : (doc_->source.map.empty() ? std::string("the v<index> names") : fileName(doc_->source.map));
    core::saveMarkerMap(map, path,
                        "corrected in blendmap-studio from " + from + ": " + std::to_string(moved) + " marker" +
                            (moved == 1 ? "" : "s") + " moved");
    doc_->fileMap = map;
    doc_->map = map;
    doc_->fileMarkerVertices = vertices;
    std::error_code ec;
    const fs::path abs = fs::absolute(path, ec);
    if (!doc_->source.demo) {
      doc_->source.map = ec ? path : abs.lexically_normal().string();
      doc_->source.mapEdits.clear();  // the file holds them now
    }
    pendingSource_ = doc_->source;
    mapDirty_ = false;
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

void StudioApp::updateMapSlot(ViewSlot& slot) {
  const ui::MapEditState& me = view_.mapEdit;
  if (!doc_ || !me.active) return;
  const std::vector<int> vertices = requestedMarkerVertices();
  const int nm = doc_->take.numMarkers();
  uint64_t key = mix(mix(slot.builtRevision + 11, static_cast<uint64_t>(slot.builtFrame + 2)),
                     mix(static_cast<uint64_t>(me.marker + 3), reinterpret_cast<uintptr_t>(doc_.get())));
  key = mix(key, mix(static_cast<uint64_t>(mapShown_.marker + 5),
                     mix(static_cast<uint64_t>(mapShown_.from + 7), static_cast<uint64_t>(mapShown_.to + 9))));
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
  if (mapShown_.marker >= 0 && mapShown_.from >= 0 && mapShown_.to >= 0 && mapShown_.from < nv && mapShown_.to < nv) {
    pts.push_back(vertexAt(mapShown_.from));
    cols.push_back(oldColor);
    pts.push_back(vertexAt(mapShown_.to));
    cols.push_back(newColor);
    lines.push_back(vertexAt(mapShown_.from));
    lines.push_back(vertexAt(mapShown_.to));
    lineCols.push_back(oldColor);
    lineCols.push_back(newColor);
  }
  if (me.marker >= 0 && me.marker < nm) {
    const int v = vertices[me.marker];
    if (v >= 0 && v < nv && !(mapShown_.marker == me.marker && mapShown_.to == v)) {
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

void StudioApp::updateMapModel() {
  ui::MapEditorModel& mm = model_.mapEditor;
  mm.rebuilding = rebuilding();
  if (!mm.rebuilding) {
    mm.rebuildProgress = 0.0;
    mm.rebuildStage.clear();
  }
  if (!doc_) return;
  const core::Take& take = doc_->take;
  const int nm = take.numMarkers();
  if (static_cast<int>(mm.markers.size()) != nm) {
    mm.markers = take.markerNames;
    mm.heldOut.assign(nm, 1);
    for (int m : doc_->retargeter->featureMarkers()) mm.heldOut[m] = 0;
  }
  mm.vertices = requestedMarkerVertices();
  mm.fileVertices = doc_->fileMarkerVertices;
  mm.edited = 0;
  for (int m = 0; m < nm; ++m) mm.edited += mm.vertices[m] != mm.fileVertices[m];
  mm.unsaved = mapDirty_;
  mm.mapPath = doc_->source.demo ? "" : doc_->source.map;
  mm.canUndo = !mapUndo_.empty();
  mm.undoText.clear();
  if (mm.canUndo) {
    const MapEdit& e = mapUndo_.back();
    mm.undoText = take.markerNames[e.marker] + " " + std::to_string(e.from) + " -> " + std::to_string(e.to);
  }
  mm.lastMarker = mapShown_.marker;
  mm.lastFrom = mapShown_.from;
  mm.lastTo = mapShown_.to;
  // Errors on the shown frame (first viewport): target marker to its vertex on the blended mesh.
  const ViewSlot& slot = slots_[0];
  mm.error.assign(nm, kNaN);
  const int nv = static_cast<int>(slot.mesh.positions.rows());
  for (int m = 0; m < nm && m < slot.markerPositions.rows(); ++m) {
    const int v = doc_->markerVertices[m];
    if (v < 0 || v >= nv || !std::isfinite(slot.markerPositions(m, 0))) continue;
    mm.error[m] = (slot.markerPositions.row(m) - slot.mesh.positions.row(v)).norm();
  }
  const ui::MapEditState& me = view_.mapEdit;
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
  for (int i = 0; i < numViews() && i < static_cast<int>(rects_.size()); ++i) {
    const ViewSlot& s = slots_[i];
    const render::ViewRect& r = rects_[i];
    const int snv = static_cast<int>(s.mesh.positions.rows());
    for (int m = 0; m < nm; ++m) {
      const int v = mm.vertices[m];
      const int shownVertex = doc_->markerVertices[m];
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
      if (!camera_.project(p, r.width, r.height, px)) continue;
      if (px.x() < 0 || px.y() < 0 || px.x() >= r.width || px.y() >= r.height) continue;
      mm.labels.push_back(ui::ScreenLabel{i, px.x(), px.y(), take.markerNames[m], m == me.marker});
    }
  }
}

}  // namespace blendmap::studio
