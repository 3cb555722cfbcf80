// Metrics on tiny sequences whose values are computed by hand (method.md, "Metrics").

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/formats/rig.h"
#include "core/metrics/frame_metrics.h"
#include "core/metrics/metrics.h"
#include "core/model/feature_graph.h"
#include "core/model/label_set.h"

namespace blendmap::core {
namespace {

TEST(Metrics, LabelMetricsByHand) {
  // P = 3 poses: labels 0 = {0,1}, 1 = {0,2}, 2 = {1,2}. Chain 0 - 1 - 2.
  const LabelSet labels(3);
  ASSERT_EQ(labels.index(0, 1), 0);
  ASSERT_EQ(labels.index(0, 2), 1);
  ASSERT_EQ(labels.index(1, 2), 2);
  const FeatureGraph g = graphFromEdges(3, {{0, 1}, {1, 2}});
  const std::vector<std::vector<int>> seq = {
      {0, 0, 1},  // edges: same, differ -> 1/2; poses {0,1,2} -> 3
      {0, 1, 1},  // 1 flip; edges: differ, same -> 1/2; poses 3
      {0, 1, 1},  // 0 flips; 1/2; 3
      {2, 2, 2},  // 3 flips; 0; poses {1,2} -> 2
  };
  TakeMetrics m;
  labelMetrics(seq, g, labels, m);
  EXPECT_DOUBLE_EQ(m.labelFlips, 4.0 / 9.0);  // 4 flips over 3 features x 3 frames after the first
  EXPECT_DOUBLE_EQ(m.edgeDiscontinuity, (0.5 + 0.5 + 0.5 + 0.0) / 4.0);
  EXPECT_DOUBLE_EQ(m.posesPerFrame, (3 + 3 + 3 + 2) / 4.0);
  EXPECT_EQ(m.frameFlips, (std::vector<int>{0, 1, 0, 3}));
  EXPECT_EQ(m.framePoses, (std::vector<int>{3, 3, 3, 2}));
}

TEST(Metrics, LabelMetricsEdgeCases) {
  const LabelSet labels(4);
  // One frame: no flips can be counted.
  TakeMetrics one;
  labelMetrics({{0, 5, 5}}, graphFromEdges(3, {{0, 2}}), labels, one);
  EXPECT_EQ(one.labelFlips, 0.0);
  EXPECT_EQ(one.edgeDiscontinuity, 1.0);  // {0,1} vs {2,3}
  EXPECT_EQ(one.posesPerFrame, 4.0);
  // No edges: discontinuity is 0; the same label everywhere uses two poses.
  TakeMetrics flat;
  labelMetrics({{3, 3}, {3, 3}}, graphFromEdges(2, {}), labels, flat);
  EXPECT_EQ(flat.edgeDiscontinuity, 0.0);
  EXPECT_EQ(flat.posesPerFrame, 2.0);
  EXPECT_EQ(flat.labelFlips, 0.0);
  // A label that shares one pose still counts as a flip (flips compare labels, not poses).
  TakeMetrics share;
  labelMetrics({{labels.index(0, 1)}, {labels.index(0, 2)}}, graphFromEdges(1, {}), labels, share);
  EXPECT_EQ(share.labelFlips, 1.0);
  EXPECT_EQ(share.posesPerFrame, 2.0);
}

TEST(FrameMetrics, LabelsAndSetsByHand) {
  const LabelSet labels(4);
  const std::vector<int> before = {labels.index(0, 1), labels.index(1, 2), labels.index(2, 3)};
  const std::vector<int> now = {labels.index(0, 1), labels.index(0, 1), labels.index(2, 3)};
  FrameMetrics m;
  measureLabels(now, &before, labels, m);
  EXPECT_EQ(m.flips, 1);
  EXPECT_EQ(m.poses, 4) << "poses 0, 1, 2, 3";
  EXPECT_EQ(m.poseSets, 2);
  measureLabels(now, nullptr, labels, m);
  EXPECT_EQ(m.flips, 0) << "a first frame has no flips";
  // The same frames as pose masks give the same numbers.
  auto masks = [&](const std::vector<int>& t) {
    std::vector<uint64_t> out;
    for (int l : t) out.push_back((uint64_t(1) << labels.poseA(l)) | (uint64_t(1) << labels.poseB(l)));
    return out;
  };
  const std::vector<uint64_t> mb = masks(before), mn = masks(now);
  FrameMetrics s;
  measureSetLabels(mn, &mb, s);
  EXPECT_EQ(s.flips, 1);
  EXPECT_EQ(s.poses, 4);
  EXPECT_EQ(s.poseSets, 2);
}

TEST(FrameMetrics, MarkersApartFromHeldOutAndDenseByHand) {
  // Markers at vertices 2, 0, 1; marker 1 held out, marker 2 missing.
  Eigen::MatrixXd output(3, 3), targets(3, 3), truth(3, 3), neutral = Eigen::MatrixXd::Zero(3, 3);
  output << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  targets << 2, 3, 0, 0, 0, 4, NAN, NAN, NAN;
  truth << 0, 1, 0, 1, 0, 0, 2, 0, 2;
  FrameMetrics m;
  measureMarkers(output, targets, {2, 0, 1}, {false, true, false}, m);
  EXPECT_EQ(m.markerCount, 1);
  EXPECT_DOUBLE_EQ(m.markerSq, 9.0);
  EXPECT_EQ(m.heldoutCount, 1);
  EXPECT_DOUBLE_EQ(m.heldoutSq, 16.0);
  EXPECT_FLOAT_EQ(m.markerError[0], 3.0f);
  EXPECT_FLOAT_EQ(m.markerError[1], 4.0f);
  EXPECT_TRUE(std::isnan(m.markerError[2]));
  EXPECT_DOUBLE_EQ(m.markerRms(), 3.0);
  EXPECT_EQ(m.denseRms(), -1.0) << "no truth measured yet";
  measureDense(output, truth, neutral, {0, 2}, m);  // vertex 1 does not move
  EXPECT_EQ(m.denseCount, 2);
  EXPECT_DOUBLE_EQ(m.denseSq, 1.0 + 4.0);
  EXPECT_DOUBLE_EQ(m.nothingSq, 1.0 + 8.0);
}

TEST(Metrics, DenseRmsJitterAndMarkersByHand) {
  // Three vertices on a line; 0 and 2 are "moving", 1 is not (its errors must not count).
  Eigen::MatrixXd neutral(3, 3);
  neutral << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  MetricsAccumulator acc(neutral, {0, 2});
  const std::vector<int> markerVertices = {0, 1, 2};
  const std::vector<bool> heldOut = {false, true, false};
  for (int f = 0; f < 4; ++f) {
    // Truth moves quadratically: second difference (0, 2, 0) at both moving vertices.
    Eigen::MatrixXd truth = neutral;
    truth.row(0) += Eigen::RowVector3d(0, f * f, 0);
    truth.row(2) += Eigen::RowVector3d(0, f * f, 0);
    truth.row(1) += Eigen::RowVector3d(100, 100, 100);
    // Output: vertex 0 off by a constant (1, 0, 0); vertex 2 off by (0, 0, 2 (-1)^f), which jitters.
    Eigen::MatrixXd out = truth;
    out.row(0) += Eigen::RowVector3d(1, 0, 0);
    out.row(2) += Eigen::RowVector3d(0, 0, 2.0 * (f % 2 ? -1 : 1));
    out.row(1) = Eigen::RowVector3d(-50, 0, 0);
    // Targets: marker 0 is 3 away, marker 1 (held out) 4 away, marker 2 1 away and missing on frame 1.
    Eigen::MatrixXd targets(3, 3);
    targets.row(0) = out.row(0) + Eigen::RowVector3d(3, 0, 0);
    targets.row(1) = out.row(1) + Eigen::RowVector3d(0, 4, 0);
    targets.row(2) = out.row(2) + Eigen::RowVector3d(0, 0, 1);
    if (f == 1) targets.row(2).setConstant(NAN);
    acc.addFrame(out, targets, markerVertices, heldOut, &truth);
  }
  TakeMetrics m;
  acc.finish(m);
  // Per frame the squared errors at the moving vertices are 1 and 4.
  EXPECT_DOUBLE_EQ(m.denseRms, std::sqrt(2.5));
  ASSERT_EQ(m.frameDenseRms.size(), 4u);
  for (double r : m.frameDenseRms) EXPECT_DOUBLE_EQ(r, std::sqrt(2.5));
  // Do nothing: |neutral - truth|^2 = f^4 at each moving vertex: 2 (0 + 1 + 16 + 81) / 8.
  EXPECT_DOUBLE_EQ(m.denseRmsDoNothing, std::sqrt(196.0 / 8.0));
  // Jitter over frames 1 and 2 (the ones with both neighbours): truth 2 per vertex; output 2 at vertex 0 and
  // |(0, 2, +-8)| = sqrt(68) at vertex 2 (second difference of 2 (-1)^f is +-8).
  EXPECT_NEAR(m.jitterRatio, (2 * (2 + std::sqrt(68.0))) / (2 * (2 + 2.0)), 1e-12);
  EXPECT_TRUE(m.hasTruth());
  // Marker RMS: marker 0 (9 per frame, 4 frames) and marker 2 (1 per frame, 3 frames); held out: 16 per frame.
  EXPECT_DOUBLE_EQ(m.markerRms, std::sqrt((4 * 9.0 + 3 * 1.0) / 7.0));
  EXPECT_DOUBLE_EQ(m.heldoutMarkerRms, 4.0);
  // Do nothing at the held-out marker: its target (-50, 4, 0) against the neutral's vertex 1, (1, 0, 0).
  EXPECT_DOUBLE_EQ(m.heldoutMarkerRmsDoNothing, std::sqrt(51.0 * 51.0 + 16.0));
  ASSERT_EQ(m.frameMarkerRms.size(), 4u);
  EXPECT_DOUBLE_EQ(m.frameMarkerRms[0], std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(m.frameMarkerRms[1], 3.0);
}

TEST(Metrics, MarkerOnlyFramesAndNoTruth) {
  Eigen::MatrixXd neutral = Eigen::MatrixXd::Zero(2, 3);
  MetricsAccumulator acc(neutral, {0, 1});
  Eigen::MatrixXd at(2, 3), targets(2, 3);
  at << 0, 0, 0, 1, 1, 1;
  targets << 0, 0, 2, 1, 1, 1;
  acc.addMarkerFrame(at, targets, {});
  TakeMetrics m;
  acc.finish(m);
  EXPECT_DOUBLE_EQ(m.markerRms, std::sqrt(4.0 / 2.0));
  EXPECT_TRUE(std::isnan(m.heldoutMarkerRms));
  EXPECT_TRUE(std::isnan(m.heldoutMarkerRmsDoNothing));
  EXPECT_FALSE(m.hasTruth());
  EXPECT_TRUE(std::isnan(m.denseRms));
  EXPECT_TRUE(std::isnan(m.jitterRatio));
}

TEST(Metrics, MovingVerticesUseOnePercentOfTheLargestDisplacement) {
  Rig rig;
  rig.neutral = Eigen::MatrixXd::Zero(5, 3);
  rig.poseNames = {"a", "b"};
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(5, 3), b = Eigen::MatrixXd::Zero(5, 3);
  a(1, 0) = 0.005;  // 0.5%: still
  a(2, 1) = 0.02;   // 2%: moving
  b(3, 2) = -1.0;   // the largest
  b(4, 0) = 0.01;   // exactly 1%: not "more than"
  rig.deltas = {a, b};
  EXPECT_EQ(rig.movingVertices(), (std::vector<int>{2, 3}));
}

}  // namespace
}  // namespace blendmap::core
