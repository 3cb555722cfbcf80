// Retargeter's cache of per-frame unary costs: least-recently-used eviction under a byte cap, frames larger than the
// cap, precompute stopping at the cap, a whole solve computing each frame once whatever the cap, identical results
// with any cap and any number of threads.

#include <gtest/gtest.h>

#include <vector>

#include "core/model/patch_costs.h"
#include "core/retarget/retargeter.h"
#include "support/grid_rig.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

struct Scene {
  test::GridRigOptions options;
  Rig rig;
  Take take;
  std::vector<int> markers;
};

Scene makeScene(int frames = 12) {
  Scene s;
  s.options.poses = 6;
  s.rig = test::makeGridRig(s.options);
  s.markers = test::gridLattice(s.options, 4);
  s.take = test::makeGridTake(s.rig, s.markers, frames, 41);
  s.take.source = "cache-test";
  return s;
}

RetargetSetup setupWithCap(size_t cap, int threads = 1) {
  RetargetSetup setup;
  setup.alignment.stabilize = false;
  setup.threads = threads;
  setup.unaryCacheBytes = cap;
  return setup;
}

size_t frameBytes(const Scene& s) {
  Retargeter r(test::shared(s.rig), test::shared(s.take), s.markers, setupWithCap(size_t(1) << 30));
  return r.frameCosts(0)->bytes();
}

TEST(UnaryCache, EvictsTheLeastRecentlyUsedFrame) {
  const Scene s = makeScene();
  const size_t bytes = frameBytes(s);
  Retargeter r(test::shared(s.rig), test::shared(s.take), s.markers,
               setupWithCap(3 * bytes + bytes / 2));  // room for three frames
  for (int f : {0, 1, 2}) r.frameCosts(f);
  EXPECT_EQ(r.unaryFramesComputed(), 3);
  EXPECT_EQ(r.cachedBytes(), 3 * bytes);
  r.frameCosts(0);  // a hit: 0 becomes the most recent, 1 the least
  EXPECT_EQ(r.unaryFramesComputed(), 3);
  r.frameCosts(3);
  EXPECT_EQ(r.unaryFramesComputed(), 4);
  EXPECT_EQ(r.cacheEvictions(), 1);
  EXPECT_TRUE(r.isCached(0));
  EXPECT_FALSE(r.isCached(1)) << "insertion order (FIFO) would have evicted 0";
  EXPECT_TRUE(r.isCached(2));
  EXPECT_TRUE(r.isCached(3));
  r.frameCosts(1);  // recomputed; now 2 is the least recently used
  EXPECT_EQ(r.unaryFramesComputed(), 5);
  EXPECT_FALSE(r.isCached(2));
  EXPECT_TRUE(r.isCached(0) && r.isCached(1) && r.isCached(3));
  EXPECT_LE(r.cachedBytes(), 3 * bytes + bytes / 2);
  // An evicted frame's costs stay valid for whoever still holds them, and equal a fresh computation.
  auto held = r.frameCosts(0);
  for (int f : {4, 5, 6}) r.frameCosts(f);
  EXPECT_FALSE(r.isCached(0));
  Retargeter fresh(test::shared(s.rig), test::shared(s.take), s.markers, setupWithCap(size_t(1) << 30));
  EXPECT_EQ(held->unary, fresh.frameCosts(0)->unary);
}

TEST(UnaryCache, FrameLargerThanTheCapIsNotCachedNorComputedTwice) {
  const Scene s = makeScene();
  Retargeter r(test::shared(s.rig), test::shared(s.take), s.markers, setupWithCap(frameBytes(s) / 2));
  auto a = r.frameCosts(3);
  auto b = r.frameCosts(3);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(r.unaryFramesComputed(), 1);
  EXPECT_EQ(r.cachedBytes(), 0u);
  EXPECT_FALSE(r.isCached(3));
  r.frameCosts(4);
  r.frameCosts(3);
  EXPECT_EQ(r.unaryFramesComputed(), 3);
}

TEST(UnaryCache, PrecomputeStopsAtTheCap) {
  const Scene s = makeScene(20);
  const size_t bytes = frameBytes(s);
  Retargeter r(test::shared(s.rig), test::shared(s.take), s.markers, setupWithCap(5 * bytes + bytes / 2, 2));
  r.precompute();
  EXPECT_LE(r.cachedBytes(), 5 * bytes + bytes / 2);
  EXPECT_LE(r.unaryFramesComputed(), 7) << "two threads may each compute one frame past the cap";
  EXPECT_GE(r.unaryFramesComputed(), 5);
}

TEST(UnaryCache, AnyCapGivesTheSameSolveAndComputesEachFrameOnce) {
  const Scene s = makeScene(16);
  const size_t bytes = frameBytes(s);
  SolveParams params;
  Retargeter big(test::shared(s.rig), test::shared(s.take), s.markers, setupWithCap(size_t(1) << 30));
  const TakeSolution ref = big.solve(params);
  for (size_t cap : {size_t(0), bytes / 2, 2 * bytes, 5 * bytes}) {
    Retargeter r(test::shared(s.rig), test::shared(s.take), s.markers, setupWithCap(cap));
    const TakeSolution sol = r.solve(params);
    EXPECT_EQ(r.unaryFramesComputed(), s.take.numFrames()) << "cap " << cap;
    ASSERT_EQ(sol.frames.size(), ref.frames.size());
    for (size_t f = 0; f < sol.frames.size(); ++f) {
      EXPECT_EQ(sol.frames[f].pairs().labels, ref.frames[f].pairs().labels) << "cap " << cap << " frame " << f;
      EXPECT_EQ(sol.frames[f].energy().total(), ref.frames[f].energy().total());
    }
  }
}

TEST(UnaryCache, ThreadsGiveTheSameCosts) {
  const Scene s = makeScene(10);
  Retargeter one(test::shared(s.rig), test::shared(s.take), s.markers, setupWithCap(size_t(1) << 30, 1));
  Retargeter three(test::shared(s.rig), test::shared(s.take), s.markers, setupWithCap(size_t(1) << 30, 3));
  one.precompute();
  three.precompute();
  for (int f = 0; f < s.take.numFrames(); ++f) EXPECT_EQ(one.frameCosts(f)->unary, three.frameCosts(f)->unary);
  // Features split over threads within one frame: every vertex of the grid a feature (400), mesh-edge graph.
  test::GridRigOptions o;
  o.poses = 7;
  const Rig rig = test::makeGridRig(o);
  std::vector<int> fv(rig.numVertices());
  for (int v = 0; v < rig.numVertices(); ++v) fv[v] = v;
  FeatureGraphOptions g;
  g.kind = GraphKind::MeshEdges;
  const FeatureGraph graph = buildFeatureGraph(rig, buildMeshTopology(rig), fv, g);
  const PatchCostModel model(rig, fv, graph);
  Eigen::MatrixXd disp = Eigen::MatrixXd::Random(rig.numVertices(), 3);
  disp.row(17).setConstant(NAN);
  const FrameProjection frame = model.project(disp);
  const size_t n = fv.size() * model.labels().size();
  std::vector<float> a(n), b(n);
  model.unary(frame, a.data(), 1);
  model.unary(frame, b.data(), 5);
  EXPECT_EQ(a, b);
}

// The cache class on its own, with costs that are just numbers: frame f's unary holds f * 1000 + k.
struct FakeCosts {
  std::vector<size_t> capacityOnEntry;  ///< per computation: the buffer's capacity handed to compute (0: fresh)
  UnaryCache::Compute compute() {
    return [this](int f, FrameCosts& out) {
      capacityOnEntry.push_back(out.unary.capacity());
      out.unary.resize(1000);
      for (int k = 0; k < 1000; ++k) out.unary[k] = static_cast<float>(f * 1000 + k);
    };
  }
};

TEST(UnaryCache, ReusesTheBuffersOfEvictedFramesNobodyHolds) {
  FakeCosts fake;
  UnaryCache cache(10, 2 * 1000 * sizeof(float));  // room for two frames
  cache.get(0, fake.compute());
  cache.get(1, fake.compute());
  const std::shared_ptr<const FrameCosts> held = cache.get(1, fake.compute());  // a hit: 0 is now the oldest
  EXPECT_EQ(cache.framesComputed(), 2);
  cache.get(2, fake.compute());  // evicts 0, whose buffer nobody holds
  EXPECT_FALSE(cache.contains(0));
  cache.get(3, fake.compute());  // gets 0's buffer; evicts 1, which `held` still holds
  EXPECT_FALSE(cache.contains(1));
  cache.get(4, fake.compute());  // so this one gets a fresh buffer
  ASSERT_EQ(fake.capacityOnEntry.size(), 5u);
  EXPECT_EQ(fake.capacityOnEntry[0], 0u);
  EXPECT_EQ(fake.capacityOnEntry[1], 0u);
  EXPECT_EQ(fake.capacityOnEntry[2], 0u);
  EXPECT_GE(fake.capacityOnEntry[3], 1000u) << "frame 3 reuses evicted frame 0's buffer";
  EXPECT_EQ(fake.capacityOnEntry[4], 0u) << "frame 1's buffer was still held: not reused";
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(held->unary[k], static_cast<float>(1000 + k)) << "held costs intact";
  for (int f : {3, 4}) {
    const auto c = cache.get(f, fake.compute());
    for (int k = 0; k < 1000; ++k) ASSERT_EQ(c->unary[k], static_cast<float>(f * 1000 + k)) << "frame " << f;
  }
  EXPECT_EQ(cache.framesComputed(), 5);
  EXPECT_EQ(cache.evictions(), 3) << "0, 1 and 2";
  EXPECT_EQ(cache.bytes(), 2 * 1000 * sizeof(float));
}

}  // namespace
}  // namespace blendmap::core
