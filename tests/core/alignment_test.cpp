// alignTake against a take made by hand: rig-space markers from known weights, per-frame rigid head motion, then a
// known similarity into "capture" space. Alignment must recover the similarity, remove the head motion to ~1e-9 and
// return the rig-space displacements; a stable marker that moves must be rejected as an outlier.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "core/align/alignment.h"
#include "core/util/error.h"
#include "support/grid_rig.h"
#include "support/oracles.h"

namespace blendmap::core {
namespace {

using test::Rng;

Eigen::Matrix3d randomRotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return q.toRotationMatrix();
}

struct AlignScene {
  test::GridRigOptions options;
  Rig rig;
  std::vector<int> markerVertices;
  std::vector<int> staticMarkers;         ///< markers on vertices no pose moves
  std::vector<Eigen::MatrixXd> rigSpace;  ///< per frame, the true rig-space marker positions
  std::vector<Eigen::Isometry3d> head;    ///< per frame, the head motion applied in rig space
  double scale = 0;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  Take take;
};

// `blockMotion` scales the poses over the "stable" block (0: it never moves, as the forehead of an ideal rig).
AlignScene makeAlignScene(int frames, uint32_t seed, double blockMotion = 0.0) {
  AlignScene s;
  s.options.seed = seed;
  s.rig = test::makeGridRig(s.options);
  // A block of the face never moves (the forehead): rows 14.. and columns ..6. Its markers are the stable ones.
  for (auto& d : s.rig.deltas)
    for (int r = 14; r < s.options.rows; ++r)
      for (int c = 0; c <= 6; ++c) d.row(test::gridVertex(s.options, r, c)) *= blockMotion;
  Rng rng(seed);
  for (int r : {1, 4, 7, 10, 13})
    for (int c : {2, 6, 10, 14, 17}) s.markerVertices.push_back(test::gridVertex(s.options, r, c));
  for (auto [r, c] : std::vector<std::pair<int, int>>{{15, 1}, {15, 4}, {17, 2}, {17, 6}, {19, 0}, {19, 3}, {19, 6}}) {
    s.staticMarkers.push_back(static_cast<int>(s.markerVertices.size()));
    s.markerVertices.push_back(test::gridVertex(s.options, r, c));
  }
  // Markers elsewhere on the upper face, moving.
  for (int c : {10, 14, 18}) s.markerVertices.push_back(test::gridVertex(s.options, 17, c));
  const int nm = static_cast<int>(s.markerVertices.size());
  s.scale = 7.5;  // e.g. capture in millimetres, rig in other units
  s.rotation = randomRotation(rng);
  s.translation = Eigen::Vector3d(120.0, -40.0, 900.0);
  s.take.source = "capture.csv";
  s.take.fps = 60;
  for (int m = 0; m < nm; ++m) s.take.markerNames.push_back("m" + std::to_string(m));
  const Eigen::Vector3d axis = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
  for (int f = 0; f < frames; ++f) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(s.rig.numPoses());
    if (f > 0)
      for (int p = 0; p < s.rig.numPoses(); ++p) w[p] = rng.uniform(0.0, 0.4);
    const Eigen::MatrixXd mesh = s.rig.evaluate(w);
    Eigen::MatrixXd X(nm, 3);
    for (int m = 0; m < nm; ++m) X.row(m) = mesh.row(s.markerVertices[m]);
    Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
    if (f > 0) {
      H.linear() = Eigen::AngleAxisd(0.25 * std::sin(0.3 * f), axis).toRotationMatrix();
      H.translation() = Eigen::Vector3d(0.5 * std::sin(0.2 * f), 0.3 * f / frames, -0.4 * std::cos(0.1 * f) + 0.4);
    }
    Eigen::MatrixXd capture(nm, 3);
    for (int m = 0; m < nm; ++m)
      capture.row(m) = (s.scale * s.rotation * (H * Eigen::Vector3d(X.row(m).transpose())) + s.translation).transpose();
    s.rigSpace.push_back(X);
    s.head.push_back(H);
    s.take.frameNumbers.push_back(100 + f);
    s.take.positions.push_back(capture);
  }
  return s;
}

TEST(Alignment, RecoversSimilarityAndRemovesHeadMotion) {
  AlignScene s = makeAlignScene(30, 3);
  // Some occlusion, including one stable marker on some frames (the fit must cope with 6 of 7).
  s.take.positions[4].row(3).setConstant(NAN);
  s.take.positions[9].row(s.staticMarkers[2]).setConstant(NAN);
  s.take.positions[17].row(0).setConstant(NAN);
  const Alignment a = alignTake(s.take, s.rig, s.markerVertices);
  EXPECT_EQ(a.neutralFrameIndex, 0);
  // x_rig = scale R x + t inverts x = s R0 X + t0.
  EXPECT_NEAR(a.scale, 1.0 / s.scale, 1e-12);
  EXPECT_LT((a.rotation - s.rotation.transpose()).norm(), 1e-10);
  EXPECT_LT((a.translation + a.scale * a.rotation * s.translation).norm(), 1e-9);
  EXPECT_LT(a.neutralRms, 1e-9);
  // The automatic stable markers are the ones no pose moves.
  std::vector<int> stable = a.stableMarkers;
  EXPECT_EQ(stable, s.staticMarkers);
  EXPECT_EQ(a.framesWithoutStableFit, 0);
  ASSERT_EQ(static_cast<int>(a.aligned.size()), s.take.numFrames());
  for (int f = 0; f < s.take.numFrames(); ++f) {
    EXPECT_LT(a.stableRms[f], 1e-9) << f;
    EXPECT_LT((a.headMotion[f].matrix() - s.head[f].matrix()).norm(), 1e-9) << "frame " << f;
    for (int m = 0; m < s.take.numMarkers(); ++m) {
      if (!s.take.present(f, m)) {
        EXPECT_TRUE(std::isnan(a.aligned[f](m, 0)) && std::isnan(a.displacement[f](m, 0)));
        continue;
      }
      EXPECT_LT((a.aligned[f].row(m) - s.rigSpace[f].row(m)).norm(), 1e-9) << "frame " << f << " marker " << m;
      const Eigen::RowVector3d r = s.rigSpace[f].row(m) - s.rig.neutral.row(s.markerVertices[m]);
      EXPECT_LT((a.displacement[f].row(m) - r).norm(), 1e-9) << "frame " << f << " marker " << m;
    }
  }
}

TEST(Alignment, NeutralFrameOptionAndReference) {
  AlignScene s = makeAlignScene(12, 4);
  // Make frame 105 the neutral one: swap it with frame 100.
  std::swap(s.take.positions[0], s.take.positions[5]);
  std::swap(s.rigSpace[0], s.rigSpace[5]);
  AlignmentOptions o;
  o.neutralFrame = 105;
  o.reference = DisplacementReference::NeutralFrame;
  // Frame 105 (index 5) was captured with head motion s.head[0] = identity, so the similarity is the same.
  const Alignment a = alignTake(s.take, s.rig, s.markerVertices, o);
  EXPECT_EQ(a.neutralFrameIndex, 5);
  EXPECT_NEAR(a.scale, 1.0 / s.scale, 1e-12);
  for (int f = 0; f < s.take.numFrames(); ++f)
    for (int m = 0; m < s.take.numMarkers(); ++m) {
      // Relative to the take's own neutral frame, which here is the rig neutral itself.
      const Eigen::RowVector3d r = s.rigSpace[f].row(m) - s.rig.neutral.row(s.markerVertices[m]);
      EXPECT_LT((a.displacement[f].row(m) - r).norm(), 1e-9);
    }
  o.neutralFrame = 3;
  EXPECT_THROW(alignTake(s.take, s.rig, s.markerVertices, o), Error);  // no such frame number
}

TEST(Alignment, MovingStableMarkerIsRejected) {
  AlignScene s = makeAlignScene(20, 5);
  // One stable marker is dragged away (a raised brow, a slipping marker) on every frame after the first.
  const int bad = s.staticMarkers[1];
  for (int f = 1; f < s.take.numFrames(); ++f) s.take.positions[f].row(bad) += Eigen::RowVector3d(6.0, -4.0, 3.0);
  auto worstError = [&](const Alignment& a) {
    double worst = 0;
    for (int f = 0; f < s.take.numFrames(); ++f)
      for (int m = 0; m < s.take.numMarkers(); ++m)
        if (m != bad) worst = std::max(worst, (a.aligned[f].row(m) - s.rigSpace[f].row(m)).norm());
    return worst;
  };
  const Alignment robust = alignTake(s.take, s.rig, s.markerVertices);
  EXPECT_LT(worstError(robust), 1e-9);
  AlignmentOptions plain;
  plain.outlierFactor = 0;  // no rejection: the bad marker drags the head pose
  const Alignment dragged = alignTake(s.take, s.rig, s.markerVertices, plain);
  EXPECT_GT(worstError(dragged), 1e-3);
  // Naming stable markers explicitly works the same way.
  AlignmentOptions named;
  for (int m : s.staticMarkers) named.stableMarkers.push_back(s.take.markerNames[m]);
  const Alignment byName = alignTake(s.take, s.rig, s.markerVertices, named);
  EXPECT_LT(worstError(byName), 1e-9);
  named.stableMarkers = {"m0", "nonexistent", "m1"};
  EXPECT_THROW(alignTake(s.take, s.rig, s.markerVertices, named), Error);
}

TEST(Alignment, DegenerateNeutralFramesAreErrors) {
  AlignScene s = makeAlignScene(3, 6);
  Take sparse = s.take;
  for (int m = 2; m < sparse.numMarkers(); ++m) sparse.positions[0].row(m).setConstant(NAN);
  try {
    alignTake(sparse, s.rig, s.markerVertices);
    FAIL() << "two markers aligned";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("capture.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("100"), std::string::npos) << e.what();  // the neutral frame's number
  }
  Take line = s.take;  // all present markers on one line
  for (int m = 0; m < line.numMarkers(); ++m) line.positions[0].row(m) = Eigen::RowVector3d(m, 2.0 * m, -m);
  EXPECT_THROW(alignTake(line, s.rig, s.markerVertices), Error);
}

TEST(Alignment, ExpressionCompensationRemovesWhatStableMarkersMoved) {
  // The "stable" block moves a little under the poses, as every marker on a real face does: the stable-marker fit
  // takes that motion for head motion. Compensation (a global expression fit alternated with a rigid refit on all
  // markers) must remove most of the resulting error, more with more rounds, and change nothing on an exact scene.
  auto displacementError = [](const AlignScene& s, const Alignment& a) {
    double sum = 0;
    int n = 0;
    for (int f = 0; f < s.take.numFrames(); ++f)
      for (int m = 0; m < s.take.numMarkers(); ++m) {
        const Eigen::RowVector3d r = s.rigSpace[f].row(m) - s.rig.neutral.row(s.markerVertices[m]);
        sum += (a.displacement[f].row(m) - r).squaredNorm();
        ++n;
      }
    return std::sqrt(sum / n);
  };
  const AlignScene moving = makeAlignScene(25, 8, 0.2);
  AlignmentOptions o;
  const double plain = displacementError(moving, alignTake(moving.take, moving.rig, moving.markerVertices, o));
  o.expressionRounds = 3;
  const Alignment three = alignTake(moving.take, moving.rig, moving.markerVertices, o);
  const double few = displacementError(moving, three);
  o.expressionRounds = 30;
  const double many = displacementError(moving, alignTake(moving.take, moving.rig, moving.markerVertices, o));
  EXPECT_GT(plain, 1e-3) << "the scene must give the stable-marker fit something to get wrong";
  EXPECT_LT(few, plain);
  EXPECT_LT(many, few);
  EXPECT_LT(many, 0.2 * plain);
  ASSERT_EQ(three.compensatedRms.size(), static_cast<size_t>(moving.take.numFrames()));
  // Head motion recorded is the whole transform removed: applying its inverse to the capture gives the aligned markers.
  for (int f = 0; f < moving.take.numFrames(); ++f) {
    const Eigen::Isometry3d removed = three.headMotion[f].inverse();
    for (int m = 0; m < moving.take.numMarkers(); ++m) {
      const Eigen::Vector3d x =
          three.scale * three.rotation * moving.take.positions[f].row(m).transpose() + three.translation;
      EXPECT_LT((removed * x - three.aligned[f].row(m).transpose()).norm(), 1e-9) << f << " " << m;
    }
  }
  // A scene whose stable markers really are stable is recovered exactly with or without compensation.
  const AlignScene exact = makeAlignScene(10, 9);
  o.expressionRounds = 5;
  EXPECT_LT(displacementError(exact, alignTake(exact.take, exact.rig, exact.markerVertices, o)), 1e-6);
}

}  // namespace
}  // namespace blendmap::core
