// Schedule::Take (Retargeter::solve, refineTake) against enumeration of the whole take's energy on a tiny take (4
// features, 3 poses, 4 frames: 3^16 labellings): the take schedule's energy is never above the causal solve's and
// never below the optimum, and the reported take energy (metrics.take_energy: the frames' causal energies summed)
// is the whole-take energy recomputed from the labels. On the embedded default it lowers the energy and the flips at
// the same error.

#include <gtest/gtest.h>

#include <functional>

#include "core/retarget/retargeter.h"
#include "core/util/json.h"
#include "support/grid_rig.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

TEST(TakeSchedule, LowersTheWholeTakeEnergyAndStaysAboveTheOptimum) {
  int improved = 0, cases = 0, stuck = 0;
  for (uint32_t seed = 1; seed <= 24; ++seed) {
    test::GridRigOptions o;
    o.rows = o.cols = 8;
    o.poses = 3;
    const std::vector<int> markers = {test::gridVertex(o, 2, 2), test::gridVertex(o, 2, 5), test::gridVertex(o, 5, 2),
                                      test::gridVertex(o, 5, 5)};
    auto rig = std::make_shared<const Rig>(test::makeGridRig(o));
    auto take = std::make_shared<const Take>(test::makeGridTake(*rig, markers, 4, seed, 1.0));
    RetargetSetup setup;
    setup.alignment.stabilize = false;
    setup.threads = 1;
    Retargeter r(rig, take, markers, setup);
    SolveParams params;
    // A temporal weight large enough that the causal solve's one-frame look-back matters.
    params.ks = 0.1 + 0.05 * (seed % 4);
    params.kt = 0.5 + 0.25 * (seed % 5);
    const TakeSolution causal = r.solve(params);
    params.schedule = Schedule::Take;
    const TakeSolution whole = r.solve(params);
    const double ec = r.takeEnergy(causal), ew = r.takeEnergy(whole);
    double summed = 0.0;
    for (const FrameSolution& f : whole.frames) summed += f.energy().total();
    EXPECT_NEAR(summed, ew, 1e-6 * (1 + ew)) << "the frames' energies are the take energy";
    EXPECT_LE(ew, ec + 1e-9);
    // Enumeration over all labellings of the take (frame-major), the energy accumulated as labels are assigned.
    const int F = r.numFeatures(), L = r.labels().size(), nf = r.numFrames();
    ASSERT_EQ(L, 3);
    std::vector<std::vector<float>> unary(nf);
    for (int f = 0; f < nf; ++f) unary[f] = r.frameCosts(f)->unary;
    std::vector<int> t(static_cast<size_t>(nf) * F);
    double best = INFINITY;
    std::vector<int> bestT;
    std::function<void(int, double)> go = [&](int k, double e) {
      if (e >= best) return;
      if (k == nf * F) {
        best = e;
        bestT = t;
        return;
      }
      const int f = k / F, i = k % F;
      for (int l = 0; l < L; ++l) {
        t[k] = l;
        double d = unary[f][static_cast<size_t>(i) * L + l];
        for (int j : r.graph().neighbours[i])
          if (j < i) d += params.ks * r.labels().distance(l, t[static_cast<size_t>(f) * F + j]);
        if (f > 0) d += params.kt * r.labels().distance(l, t[static_cast<size_t>(f - 1) * F + i]);
        go(k + 1, e + d);
      }
    };
    go(0, 0.0);
    EXPECT_GE(ew, best - 1e-6) << "seed " << seed;
    ++cases;
    improved += ew < ec - 1e-9;
    stuck += ew > best + 1e-6;
  }
  // On these takes the causal solve is mostly optimal already; where it is not, the optimum relabels every frame
  // (the lead-in's tied label carried by k_t), which no single-frame move reaches: the refinement is a local
  // descent, measured here rather than hidden.
  RecordProperty("improved", improved);
  RecordProperty("above_optimum", stuck);
  std::printf("take schedule on %d tiny takes: lower than causal on %d, above the optimum on %d\n", cases, improved,
              stuck);
}

TEST(TakeSchedule, OnTheEmbeddedDefaultFewerFlipsAtTheSameError) {
  test::TempDir dir("blendmap-schedule");
  auto r = test::runCli("demo --out '" + dir.str("demo") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string base = "retarget --rig '" + dir.str("demo/rig") + "' --take '" + dir.str("demo/take/markers.csv") +
                           "' --map '" + dir.str("demo/take/map.csv") + "' --truth '" + dir.str("demo/take/truth.pc2") +
                           "' --quiet --out '";
  for (const char* s : {"causal", "take"}) {
    r = test::runCli(base + dir.str(s) + "' --schedule " + s);
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  const Json causal = *Json::parseFile(dir.str("causal/report.json")).find("metrics");
  const Json take = *Json::parseFile(dir.str("take/report.json")).find("metrics");
  auto m = [](const Json& j, const char* k) { return j.find(k)->asNumber(); };
  EXPECT_LT(m(take, "take_energy"), m(causal, "take_energy"));
  EXPECT_LT(m(take, "label_flips"), 0.95 * m(causal, "label_flips"));
  EXPECT_LT(m(take, "dense_rms"), 1.01 * m(causal, "dense_rms"));
  EXPECT_EQ(Json::parseFile(dir.str("take/report.json")).find("schedule")->asString(), "take");
}

}  // namespace
}  // namespace blendmap::core
