#include "bench_data.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "core/formats/livelink.h"
#include "core/formats/rig_io.h"

namespace blendmap::bench {

namespace {

std::string findData() {
  if (const char* env = std::getenv("BLENDMAP_SHARED_DATA")) return env;
  return BLENDMAP_SHARED_DATA;
}

core::SynthOptions takeOptions() {
  core::SynthOptions o;
  o.markers = 100;
  o.candidates = core::parseVertexRanges("0-9408", 1 << 30);
  o.noise = 0.03;
  o.occlusion = 0.01;
  o.headMotion = true;
  o.unitScale = 10.0;
  o.seed = 1;
  return o;
}

}  // namespace

BenchData& benchData() {
  static BenchData* data = [] {
    auto* d = new BenchData;
    d->dataDir = findData();
    const std::string rigDir = d->dataDir + "/ict-facekit", curves = d->dataDir + "/livelink/take_60fps.csv";
    if (!std::filesystem::is_directory(rigDir) || !std::filesystem::is_regular_file(curves)) {
      std::cerr << "blendmap-bench needs the ICT-FaceKit rig and the Live Link take: " << rigDir << " and " << curves
                << " were not found (set BLENDMAP_SHARED_DATA to the data folder).\n";
      std::exit(2);
    }
    d->rig = std::make_shared<const core::Rig>(core::loadRig(rigDir));
    const core::LiveLinkTake ll = core::readLiveLinkCsv(curves, 60.0);
    d->curves = core::bindLiveLink(ll, *d->rig).weights;
    d->take100 = core::synthesize(*d->rig, d->curves, takeOptions());
    d->retargeter100 = std::make_unique<core::Retargeter>(d->rig, std::make_shared<const core::Take>(d->take100.take),
                                                          d->take100.map.vertices);
    return d;
  }();
  return *data;
}

DenseData& denseData() {
  static DenseData* data = [] {
    BenchData& b = benchData();
    auto* d = new DenseData;
    core::SynthOptions o = takeOptions();
    o.markerVertices = core::parseVertexRanges("0-9408", b.rig->numVertices());
    o.nameByVertex = true;
    const int performance = 30;
    d->take = core::synthesize(*b.rig, b.curves.topRows(performance), o);
    core::RetargetSetup setup;
    setup.graph.kind = core::GraphKind::MeshEdges;
    setup.blend.ownVertex = true;
    setup.threads = 2;
    setup.unaryCacheBytes = size_t(1) << 30;
    d->retargeter = std::make_unique<core::Retargeter>(b.rig, std::make_shared<const core::Take>(d->take.take),
                                                       d->take.map.vertices, setup);
    return d;
  }();
  return *data;
}

int benchFrames() {
  const int all = benchData().take100.take.numFrames();
  if (const char* env = std::getenv("BLENDMAP_BENCH_FRAMES")) {
    const int n = std::atoi(env);
    if (n > 0 && n < all) return n;
  }
  return all;
}

core::SolveParams paperParams() {
  core::SolveParams p;
  p.solver = core::SolverKind::Bp;
  p.ks = 0.1;
  p.kt = 0.1;
  p.bp.maxSweeps = 6;
  p.bp.tolerance = 1e-4;
  p.bp.warmStart = true;
  return p;
}

}  // namespace blendmap::bench
