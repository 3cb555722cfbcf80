// The take-relative cost scale (cost_scale.h, issue 11): sigma^2 is the median over (feature, frame) of the patch's
// mean squared target displacement. Oracles: the median written out by sorting every sample, and the invariance it
// exists for: a take whose motions are twice as large has four times the unary costs and four times the sigma^2, so
// its normalised costs, and every solver's labels, are unchanged. Under method.md's rig scale they are not.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/model/cost_scale.h"
#include "core/retarget/retargeter.h"
#include "support/grid_rig.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(CostScale, TakeSigma2IsTheMedianOfEveryPatchSampleWrittenOut) {
  // Five features on a path 0-1-2-3-4; feature i is take marker 4 - i (markers in reverse), plus an unused marker 5.
  const FeatureGraph graph = graphFromEdges(5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}});
  const std::vector<int> featureMarkers = {4, 3, 2, 1, 0};
  test::Rng rng(7);
  std::vector<Eigen::MatrixXd> disp;
  for (int f = 0; f < 9; ++f) {
    Eigen::MatrixXd D(6, 3);
    for (int m = 0; m < 6; ++m) D.row(m) << rng.normal(), rng.normal(), 3.0 * rng.normal();
    if (f == 2) D.row(1).setConstant(kNaN);                              // feature 3 missing
    if (f == 5) D.row(4).setConstant(kNaN), D.row(3).setConstant(kNaN);  // features 0 and 1 missing: 0's patch empty
    D.row(5) *= 1000.0;                                                  // not a feature: must not count
    disp.push_back(D);
  }
  std::vector<double> samples;
  for (int f = 0; f < 9; ++f)
    for (int i = 0; i < 5; ++i) {
      double sum = 0;
      int n = 0;
      for (int j = std::max(0, i - 1); j <= std::min(4, i + 1); ++j) {
        const int m = featureMarkers[j];
        if (std::isnan(disp[f](m, 0))) continue;
        sum += disp[f].row(m).squaredNorm();
        ++n;
      }
      if (n > 0) samples.push_back(sum / n);
    }
  ASSERT_EQ(samples.size(), 44u) << "45 feature-frames less the one empty patch";
  std::sort(samples.begin(), samples.end());
  // 44 samples: the quantile 0.5 is the element at round(0.5 * 43) = 22 (nearest rank, rounding half up).
  EXPECT_DOUBLE_EQ(takeMotionSigma2(disp, featureMarkers, graph), samples[22]);
  TakeMotionOptions q;
  q.quantile = 0.0;
  EXPECT_DOUBLE_EQ(takeMotionSigma2(disp, featureMarkers, graph, q), samples.front());
  q.quantile = 1.0;
  EXPECT_DOUBLE_EQ(takeMotionSigma2(disp, featureMarkers, graph, q), samples.back());
  // No motion at all: 0, so the caller falls back to the rig's scale.
  std::vector<Eigen::MatrixXd> still(3, Eigen::MatrixXd::Zero(6, 3));
  EXPECT_EQ(takeMotionSigma2(still, featureMarkers, graph), 0.0);
  EXPECT_EQ(takeMotionSigma2({}, featureMarkers, graph), 0.0);
}

TEST(CostScale, RigSigma2IsTheMeanPoseMagnitudeAtTheVertices) {
  std::vector<Eigen::MatrixXd> deltas(2, Eigen::MatrixXd::Zero(4, 3));
  deltas[0].row(1) << 1, 2, 2;  // |.|^2 = 9
  deltas[1].row(3) << 0, 0, 3;  // 9
  deltas[1].row(1) << 1, 0, 0;  // 1
  EXPECT_DOUBLE_EQ(rigPoseSigma2(deltas, {1, 3}), (9.0 + 1.0 + 0.0 + 9.0) / 4.0);
  EXPECT_EQ(rigPoseSigma2(deltas, {}), 0.0);
}

struct ScaledScene {
  test::GridRigOptions options;
  Rig rig;
  std::vector<int> markers;
};

ScaledScene scaledScene() {
  ScaledScene s;
  s.options.poses = 6;
  s.rig = test::makeGridRig(s.options);
  s.markers = test::gridLattice(s.options, 3);
  return s;
}

// The take with every frame's displacement from the rig's neutral multiplied by `gain`.
Take scaledTake(const ScaledScene& s, double gain) {
  Take take = test::makeGridTake(s.rig, s.markers, 30, 11, 0.1);
  for (Eigen::MatrixXd& P : take.positions)
    for (size_t m = 0; m < s.markers.size(); ++m) {
      const Eigen::Index r = static_cast<Eigen::Index>(m);
      P.row(r) = s.rig.neutral.row(s.markers[m]) + gain * (P.row(r) - s.rig.neutral.row(s.markers[m]));
    }
  return take;
}

RetargetSetup setupWith(CostScale scale) {
  RetargetSetup setup;
  setup.alignment.stabilize = false;  // every grid vertex moves; head motion is alignment_test's business
  setup.alignment.reference = DisplacementReference::RigNeutral;
  setup.cost.scale = scale;
  setup.threads = 1;
  return setup;
}

std::vector<int> bpLabels(Retargeter& r, double k) {
  SolveParams bp;
  bp.solver = SolverKind::Bp;
  bp.ks = bp.kt = k;
  const TakeSolution sol = r.solve(bp);
  std::vector<int> labels;
  for (const FrameSolution& f : sol.frames)
    labels.insert(labels.end(), f.pairs().labels.begin(), f.pairs().labels.end());
  return labels;
}

TEST(CostScale, TakeScaleMakesLabelsInvariantToTheSizeOfTheTakesMotion) {
  const ScaledScene s = scaledScene();
  const auto take1 = test::shared(scaledTake(s, 1.0)), take2 = test::shared(scaledTake(s, 2.0));
  const auto rig = test::shared(s.rig);
  Retargeter t1(rig, take1, s.markers, setupWith(CostScale::Take));
  Retargeter t2(rig, take2, s.markers, setupWith(CostScale::Take));
  EXPECT_EQ(t1.costs().usedScale(), CostScale::Take);
  EXPECT_NEAR(t2.takeSigma2(), 4.0 * t1.takeSigma2(), 1e-9 * t2.takeSigma2());
  EXPECT_EQ(t1.costs().sigma2(), t1.takeSigma2());
  EXPECT_EQ(t1.costs().rigSigma2(), t2.costs().rigSigma2()) << "the rig's scale does not depend on the take";
  // k = 0.3 is strong enough that the labels depend on it (it differs from the independent argmin).
  const std::vector<int> l1 = bpLabels(t1, 0.3), l2 = bpLabels(t2, 0.3);
  EXPECT_EQ(l1, l2) << "twice the motion, same normalised costs: the same labels";

  // Under the rig's scale the same absolute k (k_rig = k sigma_take^2 / sigma_rig^2 on the first take) gives the
  // first take's labels, but on the second take its unaries are 4x larger than the smoothness: it smooths less.
  Retargeter r1(rig, take1, s.markers, setupWith(CostScale::Rig));
  Retargeter r2(rig, take2, s.markers, setupWith(CostScale::Rig));
  EXPECT_EQ(r1.costs().sigma2(), r2.costs().sigma2());
  const double kRig = 0.3 * t1.costs().sigma2() / r1.costs().sigma2();
  auto disagreement = [](const std::vector<int>& a, const std::vector<int>& b) {
    size_t n = 0;
    for (size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
    return static_cast<double>(n) / static_cast<double>(a.size());
  };
  EXPECT_LT(disagreement(bpLabels(r1, kRig), l1), 0.01) << "the same absolute k, up to float rounding of the costs";
  EXPECT_GT(disagreement(bpLabels(r2, kRig), l2), 0.05) << "the rig's scale: the same k means less on a larger take";
  SolveParams independent;
  independent.solver = SolverKind::Independent;
  const TakeSolution ind = t1.solve(independent);
  std::vector<int> li;
  for (const FrameSolution& f : ind.frames) li.insert(li.end(), f.pairs().labels.begin(), f.pairs().labels.end());
  EXPECT_NE(li, l1) << "k = 0.3 must matter on this take, or the invariance above proves nothing";
}

TEST(CostScale, AStillTakeIsFlooredAtAFractionOfTheRigScaleAndRawIsUnnormalised) {
  EXPECT_EQ(effectiveScale(CostScale::Take, 0.3, 1.0, 0.01).sigma2, 0.3);
  EXPECT_EQ(effectiveScale(CostScale::Take, 1e-5, 2.0, 0.01).sigma2, 0.02);
  EXPECT_EQ(effectiveScale(CostScale::Take, 1e-5, 2.0, 0.01).used, CostScale::Take);
  EXPECT_EQ(effectiveScale(CostScale::Take, 0.0, 2.0, 0.01).used, CostScale::Rig) << "no motion at all";
  EXPECT_EQ(effectiveScale(CostScale::Take, kNaN, 2.0, 0.01).sigma2, 2.0);
  EXPECT_EQ(effectiveScale(CostScale::Rig, 0.3, 2.0, 0.01).sigma2, 2.0);
  EXPECT_EQ(effectiveScale(CostScale::Raw, 0.3, 2.0, 0.01).sigma2, 1.0);

  const ScaledScene s = scaledScene();
  const auto rig = test::shared(s.rig);
  // Every frame the rig's neutral: the take's motion is float rounding, and the floor holds sigma^2 up.
  Retargeter t(rig, test::shared(scaledTake(s, 0.0)), s.markers, setupWith(CostScale::Take));
  EXPECT_LT(t.takeSigma2(), 1e-20);
  EXPECT_NEAR(t.costs().rigSigma2(), rigPoseSigma2(s.rig.deltas, t.featureVertices()), 1e-12);
  EXPECT_DOUBLE_EQ(t.costs().sigma2(), 0.01 * t.costs().rigSigma2());
  Retargeter raw(rig, test::shared(scaledTake(s, 1.0)), s.markers, setupWith(CostScale::Raw));
  EXPECT_EQ(raw.costs().usedScale(), CostScale::Raw);
  EXPECT_EQ(raw.costs().sigma2(), 1.0);
}

}  // namespace
}  // namespace blendmap::core
