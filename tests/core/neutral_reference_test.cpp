// The take's own neutral and the displacement decision (neutral_reference.h, issue 11). Oracles: a window of frames
// that are known rigid motions of one face (its median, after undoing the motion, is that face, whatever one bad
// frame holds), noise of a known sigma (its estimate is sqrt(3) sigma), and two takes whose answer is known: one made
// on the rig (displacements from the rig's neutral) and one of a face that is not the rig (from the take's own).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "core/align/alignment.h"
#include "core/align/neutral_reference.h"
#include "support/grid_rig.h"

namespace blendmap::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Isometry3d smallMotion(test::Rng& rng) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(0.05 * rng.normal(), Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized())
          .toRotationMatrix();
  T.translation() = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  return T;
}

Eigen::MatrixXd moved(const Eigen::MatrixXd& X, const Eigen::Isometry3d& T) {
  return (X * T.linear().transpose()).rowwise() + T.translation().transpose();
}

TEST(NeutralReference, TheWindowMedianIsTheFaceInTheFirstFramesPoseDespiteAnOutlierFrame) {
  test::Rng rng(3);
  const int nm = 12;
  Eigen::MatrixXd face(nm, 3);
  for (int m = 0; m < nm; ++m) face.row(m) << 10 * rng.normal(), 10 * rng.normal(), 10 * rng.normal();
  Take take;
  for (int m = 0; m < nm; ++m) take.markerNames.push_back("m" + std::to_string(m));
  std::vector<Eigen::Isometry3d> motion;
  for (int f = 0; f < 7; ++f) {
    motion.push_back(smallMotion(rng));
    take.positions.push_back(moved(face, motion.back()));
    take.frameNumbers.push_back(f);
  }
  take.positions[3].row(5) += Eigen::RowVector3d(40, -30, 25);  // a mislabelled marker in one frame
  take.positions[4].row(7).setConstant(kNaN);                   // a gap
  // Frame 1 as it is.
  EXPECT_TRUE(neutralReference(take, 1, 1).isApprox(take.positions[1], 0.0));
  // Frames 1..5: the face as frame 1 holds it; the outlier frame and the gap move nothing.
  const Eigen::MatrixXd ref = neutralReference(take, 1, 5);
  const Eigen::MatrixXd want = moved(face, motion[1]);
  // The outlier pulls frame 3's rigid fit a little (least squares over 12 markers), but the median over five frames
  // of each marker ignores a single frame: every marker lands within a small fraction of the outlier's 56 units.
  EXPECT_LT((ref - want).rowwise().norm().maxCoeff(), 0.5);
  // Without the outlier the window gives the face exactly.
  take.positions[3].row(5) -= Eigen::RowVector3d(40, -30, 25);
  EXPECT_LT((neutralReference(take, 1, 5) - want).cwiseAbs().maxCoeff(), 1e-9);
  // A marker missing from every frame of the window is missing in the reference.
  for (int f = 0; f < 7; ++f) take.positions[f].row(2).setConstant(kNaN);
  EXPECT_TRUE(std::isnan(neutralReference(take, 0, 6)(2, 0)));
}

TEST(MarkerNoise, TheEstimateOfKnownWhiteNoiseIsSqrt3Sigma) {
  test::Rng rng(5);
  Take take;
  const int nm = 30, nf = 600;
  for (int m = 0; m < nm; ++m) take.markerNames.push_back("m" + std::to_string(m));
  for (double sigma : {0.02, 0.1}) {
    take.positions.clear();
    take.frameNumbers.clear();
    for (int f = 0; f < nf; ++f) {
      Eigen::MatrixXd X(nm, 3);
      for (int m = 0; m < nm; ++m)  // slow smooth motion (a few units over the take) plus the noise
        X.row(m) << 3 * std::sin(0.01 * f + m) + sigma * rng.normal(), m + sigma * rng.normal(),
            2 * std::cos(0.013 * f) + sigma * rng.normal();
      take.positions.push_back(X);
      take.frameNumbers.push_back(f);
    }
    EXPECT_NEAR(markerNoiseLevel(take), std::sqrt(3.0) * sigma, 0.06 * std::sqrt(3.0) * sigma) << "sigma " << sigma;
  }
  take.positions.resize(2);
  take.frameNumbers.resize(2);
  EXPECT_EQ(markerNoiseLevel(take), 0.0) << "two frames have no second difference";
}

TEST(DisplacementDecision, TheThresholdIsTheNoiseTimesTheFactorOrTheDiagonalFloor) {
  const DisplacementDecision onRig = decideDisplacement(0.029, 0.01, 10.0);
  EXPECT_FALSE(onRig.takeNeutral);
  EXPECT_DOUBLE_EQ(onRig.threshold, 0.03);
  EXPECT_NE(onRig.reason.find("rig's neutral"), std::string::npos) << onRig.reason;
  const DisplacementDecision actor = decideDisplacement(0.031, 0.01, 10.0);
  EXPECT_TRUE(actor.takeNeutral);
  EXPECT_NE(actor.reason.find("take's neutral"), std::string::npos) << actor.reason;
  // A noise-free synthetic take: the floor (1e-4 of the diagonal) decides.
  EXPECT_FALSE(decideDisplacement(0.9e-4, 0.0, 1.0).takeNeutral);
  EXPECT_TRUE(decideDisplacement(1.1e-4, 0.0, 1.0).takeNeutral);
  DisplacementDecisionOptions o;
  o.noiseFactor = 10.0;
  EXPECT_FALSE(decideDisplacement(0.031, 0.01, 10.0, o).takeNeutral);
}

// A smooth take (weights varying slowly, as at capture rates) of the grid rig's markers, with white noise; when
// `otherFace` is set the performer's neutral differs from the rig's by a smooth bump (a different face).
Take smoothTake(const Rig& rig, const std::vector<int>& markers, double noise, double otherFace, uint32_t seed) {
  test::Rng rng(seed);
  Take take;
  take.source = "smooth";
  take.fps = 60;
  for (int v : markers) take.markerNames.push_back("v" + std::to_string(v));
  const int nf = 240;
  for (int f = 0; f < nf; ++f) {
    Eigen::VectorXd w(rig.numPoses());
    for (int p = 0; p < rig.numPoses(); ++p) w[p] = f < 10 ? 0.0 : 0.2 * (1 - std::cos(0.04 * (f - 10) + p));
    const Eigen::MatrixXd mesh = rig.evaluate(w);
    Eigen::MatrixXd X(markers.size(), 3);
    for (size_t m = 0; m < markers.size(); ++m) {
      const Eigen::Index r = static_cast<Eigen::Index>(m);
      const Eigen::RowVector3d p0 = rig.neutral.row(markers[m]);
      X.row(r) = mesh.row(markers[m]);
      X(r, 2) += otherFace * std::sin(0.4 * p0.x()) * std::cos(0.3 * p0.y());
      X.row(r) += noise * Eigen::RowVector3d(rng.normal(), rng.normal(), rng.normal());
    }
    take.positions.push_back(X);
    take.frameNumbers.push_back(f);
  }
  return take;
}

TEST(DisplacementDecision, AlignmentDecidesRigForATakeOnTheRigAndTakeForAnotherFace) {
  test::GridRigOptions o;
  const Rig rig = test::makeGridRig(o);
  const std::vector<int> markers = test::gridLattice(o, 3);
  AlignmentOptions options;
  options.stabilize = false;
  options.neutralFrameLast = 9;  // frames 0..9 are the neutral
  const Alignment onRig = alignTake(smoothTake(rig, markers, 0.005, 0.0, 1), rig, markers, options);
  EXPECT_EQ(onRig.reference, DisplacementReference::RigNeutral) << onRig.displacementDecision.reason;
  EXPECT_EQ(onRig.neutralFrameCount, 10);
  EXPECT_NEAR(onRig.displacementDecision.noiseLevel, std::sqrt(3.0) * 0.005, 0.2 * std::sqrt(3.0) * 0.005);
  const Alignment actor = alignTake(smoothTake(rig, markers, 0.005, 0.3, 1), rig, markers, options);
  EXPECT_EQ(actor.reference, DisplacementReference::NeutralFrame) << actor.displacementDecision.reason;
  EXPECT_GT(actor.neutralRms, actor.displacementDecision.threshold);
  // From its own neutral, the other face's displacements are the rig's motion plus noise: frame 0's are about 0.
  EXPECT_LT(actor.displacement[0].rowwise().norm().maxCoeff(), 0.05);
  // Forced, the decision is not taken but stated.
  options.reference = DisplacementReference::RigNeutral;
  const Alignment forced = alignTake(smoothTake(rig, markers, 0.005, 0.3, 1), rig, markers, options);
  EXPECT_EQ(forced.reference, DisplacementReference::RigNeutral);
  EXPECT_FALSE(forced.displacementDecision.reason.empty());
  EXPECT_GT(forced.displacement[0].rowwise().norm().maxCoeff(), 0.1) << "the face difference stays in r";
}

}  // namespace
}  // namespace blendmap::core
