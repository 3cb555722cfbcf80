#include "app/studio/document.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "core/demo/demo_scene.h"
#include "core/export/retarget_folder.h"
#include "core/formats/marker_map_edit.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/formats/take_io.h"
#include "core/mesh/mesh_geometry.h"
#include "core/mesh/polygon_mesh.h"
#include "core/mesh/triangulation.h"
#include "core/pipeline/evaluation.h"
#include "core/util/error.h"

namespace fs = std::filesystem;

namespace blendmap::studio {

namespace {
template <class T>
const T& nonNull(const std::shared_ptr<const T>& p) {
  if (!p) throw core::Error("internal: a document needs a rig and a take");
  return *p;
}
}  // namespace

Document::Document(std::shared_ptr<const core::Rig> r, std::shared_ptr<const core::Take> t)
    : sharedRig(std::move(r)), sharedTake(std::move(t)), rig(nonNull(sharedRig)), take(nonNull(sharedTake)) {}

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

core::RetargetSetup DocumentSource::applyTo(core::RetargetSetup setup) const {
  setup.alignment.reference = displacement;
  if (!stableMarkers.empty()) setup.alignment.stableMarkers = stableMarkers;
  setup.alignment.stable.choice = stableChoice;
  if (neutralFrame >= 0) setup.alignment.neutralFrame = neutralFrame;
  setup.alignment.neutralFrameLast = neutralFrameLast;
  setup.cost.scale = costScale;
  return setup;
}

std::vector<int> editedMarkerVertices(const core::Take& take, const std::vector<int>& fileVertices,
                                      const std::vector<std::pair<std::string, int>>& edits) {
  std::vector<int> out = fileVertices;
  for (const auto& [marker, vertex] : edits)
    for (int m = 0; m < take.numMarkers() && m < static_cast<int>(out.size()); ++m)
      if (take.markerNames[m] == marker) out[m] = vertex;
  return out;
}

void setMapOverride(std::vector<std::pair<std::string, int>>& edits, const std::string& marker, int vertex,
                    int fileVertex) {
  auto it = std::find_if(edits.begin(), edits.end(), [&](const auto& e) { return e.first == marker; });
  if (vertex == fileVertex) {
    if (it != edits.end()) edits.erase(it);
  } else if (it != edits.end()) {
    it->second = vertex;
  } else {
    edits.emplace_back(marker, vertex);
  }
}

core::MarkerMap mapToSave(const Document& doc, const std::vector<int>& vertices) {
  core::MarkerMap out;
  const int nv = doc.rig.numVertices();
  for (int m = 0; m < doc.take.numMarkers() && m < static_cast<int>(vertices.size()); ++m)
    core::setMarkerVertex(out, doc.take.markerNames[m], vertices[m], nv);
  for (size_t k = 0; k < doc.fileMap.markers.size(); ++k)
    if (out.find(doc.fileMap.markers[k]) < 0)
      core::setMarkerVertex(out, doc.fileMap.markers[k], doc.fileMap.vertices[k], nv);
  return out;
}

namespace {
/// Applies the source's map edits, builds the Retargeter and the viewport data (the part of a load that depends
/// on the marker map).
void prepareDocument(Document& d, const core::RetargetSetup& setup,
                     const std::function<void(double, const std::string&)>& report) {
  const int nv = d.rig.numVertices();
  d.fileMap = d.map;
  for (const auto& [marker, vertex] : d.source.mapEdits) core::setMarkerVertex(d.map, marker, vertex, nv);
  d.markerVertices = editedMarkerVertices(d.take, d.fileMarkerVertices, d.source.mapEdits);
  report(0.7, "building the feature graph and blending weights");
  d.retargeter =
      std::make_unique<core::Retargeter>(d.sharedRig, d.sharedTake, d.markerVertices, d.source.applyTo(setup));
  report(0.95, "preparing the viewport");
  d.owner.resize(nv);
  for (int v = 0; v < nv; ++v) d.owner[v] = d.retargeter->blender().dominantFeature(v);
}

/// What depends on the rig only: the face, triangles, edges, areas and bounds.
void prepareGeometry(Document& d) {
  const int nv = d.rig.numVertices();
  d.faceVertices = d.rig.movingVertices();
  d.isFace.assign(nv, 0);
  for (int v : d.faceVertices) d.isFace[v] = 1;
  d.triangles = core::triangulatePolygons(d.rig.neutral, d.rig.faceOffsets, d.rig.faceIndices).indices;
  d.edges.clear();
  for (const auto& [u, v] : core::PolygonMesh(d.rig.neutral, d.rig.faceOffsets, d.rig.faceIndices).edges()) {
    d.edges.push_back(static_cast<uint32_t>(u));
    d.edges.push_back(static_cast<uint32_t>(v));
  }
  d.vertexArea.resize(nv);
  const Eigen::VectorXd area = core::vertexAreas(d.rig.neutral, d.triangles);
  for (int v = 0; v < nv; ++v) d.vertexArea[v] = static_cast<float>(area[v]);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  auto grow = [&](int v) {
    lo = lo.cwiseMin(d.rig.neutral.row(v).transpose());
    hi = hi.cwiseMax(d.rig.neutral.row(v).transpose());
  };
  if (!d.faceVertices.empty())
    for (int v : d.faceVertices) grow(v);
  else
    for (int v = 0; v < nv; ++v) grow(v);
  d.center = (0.5 * (lo + hi)).cast<float>();
  d.radius = static_cast<float>(0.5 * (hi - lo).norm());
}
}  // namespace

std::unique_ptr<Document> loadDocument(const DocumentSource& source, const core::RetargetSetup& setup,
                                       const LoadProgress& progress) {
  auto t0 = std::chrono::steady_clock::now();
  auto report = [&](double x, const std::string& stage) {
    if (progress && !progress(x, stage)) throw core::Cancelled();
  };
  std::unique_ptr<Document> doc;
  if (source.demo) {
    report(0.0, "generating the embedded default");
    core::DemoScene scene = core::makeDemoScene();
    doc = std::make_unique<Document>(std::make_shared<const core::Rig>(std::move(scene.rig)),
                                     std::make_shared<const core::Take>(std::move(scene.take)));
    doc->map = std::move(scene.map);
    doc->fileMarkerVertices = std::move(scene.markerVertices);
    doc->truth = std::move(scene.truth);
    if (scene.truthCurves.rows() == doc->take.numFrames() && scene.truthCurves.cols() == doc->rig.numPoses())
      doc->truthCurves = std::move(scene.truthCurves);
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
    auto rig = std::make_shared<const core::Rig>(core::loadRig(source.rig, ro));
    report(0.6, "loading take");
    core::TakeLoadOptions to;
    to.fps = source.fps;
    doc =
        std::make_unique<Document>(std::move(rig), std::make_shared<const core::Take>(core::loadTake(source.take, to)));
    if (!source.map.empty()) doc->map = core::readMarkerMap(source.map, doc->rig.numVertices(), &doc->rig.neutral);
    doc->fileMarkerVertices =
        core::resolveMarkerVertices(doc->take, source.map.empty() ? nullptr : &doc->map, doc->rig.numVertices());
    if (!source.truth.empty()) {
      report(0.65, "loading truth");
      doc->truth = core::readPc2(source.truth);
      core::checkTruth(doc->truth, doc->rig.numVertices(), doc->take.numFrames(), source.truth);
    }
    const fs::path curves = fs::path(source.take).parent_path() / "truth_curves.csv";
    if (fs::exists(curves)) {
      report(0.67, "loading truth curves");
      doc->truthCurves = readTruthCurves(curves.string(), doc->rig, doc->take);
    }
  }
  doc->source = source;
  prepareDocument(*doc, setup, report);
  prepareGeometry(*doc);
  doc->loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(1.0, "ready");
  return doc;
}

Eigen::MatrixXd readTruthCurves(const std::string& path, const core::Rig& rig, const core::Take& take) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const core::CurveTable t = core::parseCurvesCsv(text.str(), path);
  // Rows by the take's frame numbers (the file may start later or skip frames); columns by pose name.
  std::unordered_map<int, int> row;
  for (size_t r = 0; r < t.frameNumbers.size(); ++r) row.emplace(t.frameNumbers[r], static_cast<int>(r));
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(take.numFrames(), rig.numPoses(), NAN);
  int matched = 0;
  for (size_t c = 0; c < t.poseNames.size(); ++c) {
    const int p = rig.poseIndex(t.poseNames[c]);
    if (p < 0) continue;
    for (int f = 0; f < take.numFrames(); ++f) {
      auto it = row.find(take.frameNumbers[f]);
      if (it != row.end()) out(f, p) = t.values(it->second, static_cast<Eigen::Index>(c)), ++matched;
    }
  }
  if (matched == 0) return {};  // another rig's or another take's curves: nothing to overlay
  return out;
}

std::unique_ptr<Document> rebuildDocument(const Document& base, const DocumentSource& source,
                                          const core::RetargetSetup& setup, const LoadProgress& progress) {
  auto t0 = std::chrono::steady_clock::now();
  auto report = [&](double x, const std::string& stage) {
    if (progress && !progress(x, stage)) throw core::Cancelled();
  };
  report(0.0, "rebuilding with the edited map");
  auto doc = std::make_unique<Document>(base.sharedRig, base.sharedTake);  // shared, not copied
  doc->source = source;
  doc->fileMap = base.fileMap;
  doc->map = base.fileMap;
  doc->fileMarkerVertices = base.fileMarkerVertices;
  doc->truthCurves = base.truthCurves;
  prepareDocument(*doc, setup, [&](double x, const std::string& stage) { report(0.3 + 0.7 * x, stage); });
  doc->faceVertices = base.faceVertices;
  doc->isFace = base.isFace;
  doc->triangles = base.triangles;
  doc->edges = base.edges;
  doc->vertexArea = base.vertexArea;
  doc->center = base.center;
  doc->radius = base.radius;
  doc->loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(1.0, "ready");
  return doc;
}

DocumentLoader::~DocumentLoader() {
  cancel();
  wait();
}

void DocumentLoader::start(const DocumentSource& source, const core::RetargetSetup& setup) {
  rebuild_ = false;
  run([source, setup](const LoadProgress& p) { return loadDocument(source, setup, p); });
}

void DocumentLoader::startRebuild(const Document& base, const DocumentSource& source,
                                  const core::RetargetSetup& setup) {
  run([&base, source, setup](const LoadProgress& p) { return rebuildDocument(base, source, setup, p); });
  rebuild_ = true;
}

void DocumentLoader::run(std::function<std::unique_ptr<Document>(const LoadProgress&)> work) {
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
  thread_ = std::thread([this, work = std::move(work)] {
    try {
      auto doc = work([this](double x, const std::string& stage) {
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
