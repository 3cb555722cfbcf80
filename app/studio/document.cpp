#include "app/studio/document.h"

#include <chrono>
#include <filesystem>

#include "core/demo/demo_scene.h"
#include "core/io/pc2.h"
#include "core/retarget/evaluation.h"
#include "core/rig/rig_io.h"
#include "core/take/take_io.h"
#include "core/util/error.h"
#include "render/mesh_data.h"

namespace blendmap::studio {

std::string DocumentSource::displayName() const {
  if (demo) return "embedded default";
  return std::filesystem::path(take).filename().string();
}

namespace {
void checkExists(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (path.empty()) throw core::Error("no " + what + " given");
  if (!std::filesystem::exists(path, ec)) throw core::Error(path + ": the " + what + " does not exist (moved?)");
}
}  // namespace

std::unique_ptr<Document> loadDocument(const DocumentSource& source, const core::RetargetSetup& setup,
                                       const LoadProgress& progress) {
  auto t0 = std::chrono::steady_clock::now();
  auto report = [&](double x, const std::string& stage) {
    if (progress && !progress(x, stage)) throw core::Cancelled();
  };
  auto doc = std::make_unique<Document>();
  doc->source = source;
  if (source.demo) {
    report(0.0, "generating the embedded default");
    core::DemoScene scene = core::makeDemoScene();
    doc->rig = std::move(scene.rig);
    doc->take = std::move(scene.take);
    doc->map = std::move(scene.map);
    doc->markerVertices = std::move(scene.markerVertices);
    doc->truth = std::move(scene.truth);
  } else {
    checkExists(source.rig, "rig");
    checkExists(source.take, "take");
    if (!source.map.empty()) checkExists(source.map, "marker map");
    if (!source.truth.empty()) checkExists(source.truth, "truth cache");
    report(0.0, "loading rig");
    core::RigLoadOptions ro;
    ro.progress = [&](int done, int total) {
      return !progress || progress(0.6 * done / std::max(1, total), "loading rig");
    };
    doc->rig = core::loadRig(source.rig, ro);
    report(0.6, "loading take");
    core::TakeLoadOptions to;
    to.fps = source.fps;
    doc->take = core::loadTake(source.take, to);
    if (!source.map.empty()) doc->map = core::readMarkerMap(source.map, doc->rig.numVertices());
    doc->markerVertices =
        core::resolveMarkerVertices(doc->take, source.map.empty() ? nullptr : &doc->map, doc->rig.numVertices());
    if (!source.truth.empty()) {
      report(0.65, "loading truth");
      doc->truth = core::readPc2(source.truth);
      core::checkTruth(doc->truth, doc->rig.numVertices(), doc->take.numFrames(), source.truth);
    }
  }
  report(0.7, "building the feature graph and blending weights");
  doc->retargeter = std::make_unique<core::Retargeter>(doc->rig, doc->take, doc->markerVertices, setup);
  report(0.95, "preparing the viewport");
  const int nv = doc->rig.numVertices();
  doc->owner.resize(nv);
  for (int v = 0; v < nv; ++v) doc->owner[v] = doc->retargeter->blender().dominantFeature(v);
  doc->faceVertices = doc->rig.movingVertices();
  doc->isFace.assign(nv, 0);
  for (int v : doc->faceVertices) doc->isFace[v] = 1;
  doc->triangles = render::triangulatePolygons(doc->rig.faceOffsets, doc->rig.faceIndices);
  doc->edges = render::polygonEdges(doc->rig.faceOffsets, doc->rig.faceIndices);
  const std::vector<int>& box = doc->faceVertices.empty() ? std::vector<int>{} : doc->faceVertices;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  auto grow = [&](int v) {
    lo = lo.cwiseMin(doc->rig.neutral.row(v).transpose());
    hi = hi.cwiseMax(doc->rig.neutral.row(v).transpose());
  };
  if (!box.empty())
    for (int v : box) grow(v);
  else
    for (int v = 0; v < nv; ++v) grow(v);
  doc->center = (0.5 * (lo + hi)).cast<float>();
  doc->radius = static_cast<float>(0.5 * (hi - lo).norm());
  doc->loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(1.0, "ready");
  return doc;
}

DocumentLoader::~DocumentLoader() {
  cancel();
  wait();
}

void DocumentLoader::start(const DocumentSource& source, const core::RetargetSetup& setup) {
  cancel();
  wait();
  cancel_ = false;
  progress_ = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stage_ = "starting";
    error_.clear();
    result_.reset();
  }
  state_ = State::Running;
  thread_ = std::thread([this, source, setup] {
    try {
      auto doc = loadDocument(source, setup, [this](double x, const std::string& stage) {
        progress_ = x;
        std::lock_guard<std::mutex> lock(mutex_);
        stage_ = stage;
        return !cancel_.load();
      });
      std::lock_guard<std::mutex> lock(mutex_);
      result_ = std::move(doc);
      state_ = State::Done;
    } catch (const core::Cancelled&) {
      state_ = State::Idle;
    } catch (const std::bad_alloc&) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = "out of memory while loading (is the rig or take unexpectedly large?)";
      state_ = State::Failed;
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = e.what();
      state_ = State::Failed;
    }
  });
}

std::string DocumentLoader::stage() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stage_;
}

std::unique_ptr<Document> DocumentLoader::take() {
  if (state_ != State::Done) return nullptr;
  wait();
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = State::Idle;
  return std::move(result_);
}

std::string DocumentLoader::takeError() {
  if (state_ != State::Failed) return "";
  wait();
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = State::Idle;
  return error_;
}

void DocumentLoader::cancel() {
  cancel_ = true;
}

void DocumentLoader::wait() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace blendmap::studio
