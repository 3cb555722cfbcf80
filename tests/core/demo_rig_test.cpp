// The embedded demo rig and demo performance (core/demo/demo_rig.h, demo_performance.h).

#include "core/demo/demo_rig.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/demo/demo_performance.h"
#include "core/formats/rig_io.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

const Rig& demoRig() {
  static const Rig rig = makeDemoRig();
  return rig;
}

/// For every vertex, the vertices at its mirror position (x -> -x). The mouth slit has two coincident vertices per
/// point (upper and lower lip), so a vertex can have two mirror candidates.
std::vector<std::vector<int>> mirrorCandidates(const Rig& rig, double tolerance) {
  const int n = rig.numVertices();
  std::vector<std::vector<int>> out(n);
  // Bucket by rounded (y, z) to keep this linear-ish.
  std::map<std::pair<long, long>, std::vector<int>> buckets;
  auto key = [&](int v) {
    return std::make_pair(std::lround(rig.neutral(v, 1) / 0.01), std::lround(rig.neutral(v, 2) / 0.01));
  };
  for (int v = 0; v < n; ++v) buckets[key(v)].push_back(v);
  for (int v = 0; v < n; ++v) {
    const Eigen::RowVector3d target(-rig.neutral(v, 0), rig.neutral(v, 1), rig.neutral(v, 2));
    const auto [ky, kz] = key(v);
    for (long dy = -1; dy <= 1; ++dy)
      for (long dz = -1; dz <= 1; ++dz) {
        auto it = buckets.find({ky + dy, kz + dz});
        if (it == buckets.end()) continue;
        for (int m : it->second)
          if ((rig.neutral.row(m) - target).norm() <= tolerance) out[v].push_back(m);
      }
  }
  return out;
}

Eigen::VectorXd flattened(const Eigen::MatrixXd& delta) {
  Eigen::VectorXd f(delta.size());
  for (int v = 0; v < delta.rows(); ++v) f.segment<3>(3 * v) = delta.row(v).transpose();
  return f;
}

TEST(DemoRig, SizeNamesAndValidity) {
  const Rig& rig = demoRig();
  EXPECT_GE(rig.numVertices(), 2000);
  EXPECT_LE(rig.numVertices(), 8000);
  EXPECT_GE(rig.numPoses(), 16);
  EXPECT_EQ(rig.source, "demo");
  EXPECT_NE(rig.neutralName.find("neutral"), std::string::npos);
  EXPECT_NO_THROW(rig.validate("demo"));
  // The ICT-FaceKit / ARKit names a Live Link Face CSV drives.
  for (const char* name : {"jawOpen", "eyeBlink_L", "eyeBlink_R", "mouthSmile_L", "mouthSmile_R", "browInnerUp_L",
                           "browDown_R", "cheekPuff_L", "noseSneer_R", "mouthFunnel", "mouthPucker", "mouthClose",
                           "jawLeft", "jawRight", "mouthLeft", "mouthRight", "mouthRollLower", "mouthShrugUpper"})
    EXPECT_GE(rig.poseIndex(name), 0) << name;
}

TEST(DemoRig, FacesAreValidPolygons) {
  const Rig& rig = demoRig();
  ASSERT_GT(rig.numFaces(), 2000);
  ASSERT_EQ(rig.faceOffsets.back(), static_cast<int>(rig.faceIndices.size()));
  std::vector<int> used(rig.numVertices(), 0);
  for (int f = 0; f < rig.numFaces(); ++f) {
    const int begin = rig.faceOffsets[f], end = rig.faceOffsets[f + 1];
    ASSERT_GE(end - begin, 3) << "face " << f;
    std::set<int> distinct;
    for (int k = begin; k < end; ++k) {
      const int idx = rig.faceIndices[k];
      ASSERT_GE(idx, 0);
      ASSERT_LT(idx, rig.numVertices());
      distinct.insert(idx);
      used[idx] = 1;
    }
    EXPECT_EQ(static_cast<int>(distinct.size()), end - begin) << "face " << f << " repeats a vertex";
    // No degenerate (zero-area) faces in the neutral.
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    auto corner = [&](int k) { return Eigen::Vector3d(rig.neutral.row(rig.faceIndices[k]).transpose()); };
    for (int k = begin + 1; k + 1 < end; ++k) area += (corner(k) - corner(begin)).cross(corner(k + 1) - corner(begin));
    EXPECT_GT(area.norm(), 1e-8) << "face " << f << " is degenerate";
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0) << "every vertex belongs to a face";
}

TEST(DemoRig, UnitsAndAxesLikeIctFaceKit) {
  const Rig& rig = demoRig();
  const Eigen::RowVector3d lo = rig.neutral.colwise().minCoeff(), hi = rig.neutral.colwise().maxCoeff();
  // Centimetres: a head about 17 cm wide, centred near the origin.
  EXPECT_GT(hi.x() - lo.x(), 15.0);
  EXPECT_LT(hi.x() - lo.x(), 19.0);
  EXPECT_NEAR(hi.x(), -lo.x(), 1e-9);
  EXPECT_GT(hi.y() - lo.y(), 20.0);
  EXPECT_LT(hi.y() - lo.y(), 32.0);
  EXPECT_LT(std::abs(0.5 * (hi.y() + lo.y())), 3.0);
  EXPECT_LT(std::abs(0.5 * (hi.z() + lo.z())), 3.0);
  // +Z towards the viewer: the nose tip is the front-most point, on the mid-plane, between the eyes and the chin.
  int tip = 0;
  rig.neutral.col(2).maxCoeff(&tip);
  EXPECT_NEAR(rig.neutral(tip, 0), 0.0, 0.3);
  const int blink = rig.poseIndex("eyeBlink_L");
  const int open = rig.poseIndex("jawOpen");
  ASSERT_GE(blink, 0);
  ASSERT_GE(open, 0);
  int lid = 0, chin = 0;
  rig.deltas[blink].rowwise().norm().maxCoeff(&lid);
  rig.deltas[open].rowwise().norm().maxCoeff(&chin);
  EXPECT_GT(rig.neutral(lid, 0), 1.0) << "_L is the character's left, +x";
  EXPECT_GT(rig.neutral(lid, 1), rig.neutral(tip, 1)) << "+Y up: the eyes are above the nose tip";
  EXPECT_LT(rig.neutral(chin, 1), rig.neutral(tip, 1)) << "the jaw is below the nose tip";
}

TEST(DemoRig, IsDeterministic) {
  const Rig a = makeDemoRig();
  const Rig& b = demoRig();
  ASSERT_EQ(a.numVertices(), b.numVertices());
  EXPECT_TRUE(a.neutral.cwiseEqual(b.neutral).all());
  EXPECT_EQ(a.poseNames, b.poseNames);
  ASSERT_EQ(a.deltas.size(), b.deltas.size());
  for (size_t p = 0; p < a.deltas.size(); ++p) EXPECT_TRUE(a.deltas[p].cwiseEqual(b.deltas[p]).all()) << a.poseNames[p];
  EXPECT_EQ(a.faceOffsets, b.faceOffsets);
  EXPECT_EQ(a.faceIndices, b.faceIndices);
}

TEST(DemoRig, LeftAndRightPosesAreMirrorImages) {
  const Rig& rig = demoRig();
  const auto mirror = mirrorCandidates(rig, 1e-9);
  for (int v = 0; v < rig.numVertices(); ++v) ASSERT_FALSE(mirror[v].empty()) << "neutral is not symmetric at " << v;
  std::vector<std::pair<std::string, std::string>> pairs = {{"jawLeft", "jawRight"}, {"mouthLeft", "mouthRight"}};
  for (const auto& name : rig.poseNames)
    if (name.size() > 2 && name.compare(name.size() - 2, 2, "_L") == 0)
      pairs.push_back({name, name.substr(0, name.size() - 2) + "_R"});
  EXPECT_GE(pairs.size(), 18u);
  for (const auto& [left, right] : pairs) {
    const int l = rig.poseIndex(left), r = rig.poseIndex(right);
    ASSERT_GE(l, 0) << left;
    ASSERT_GE(r, 0) << right << " (the mirror of " << left << ") is missing";
    const double scale = rig.deltas[l].rowwise().norm().maxCoeff();
    ASSERT_GT(scale, 0.0) << left;
    double worst = 0.0;
    for (int v = 0; v < rig.numVertices(); ++v) {
      double best = 1e30;
      for (int m : mirror[v]) {
        const Eigen::RowVector3d expected(-rig.deltas[l](m, 0), rig.deltas[l](m, 1), rig.deltas[l](m, 2));
        best = std::min(best, (rig.deltas[r].row(v) - expected).norm());
      }
      worst = std::max(worst, best);
    }
    EXPECT_LT(worst, 1e-9 * scale) << right << " is not the mirror image of " << left;
    // And the pair is not the same (or the negated) motion.
    EXPECT_GT((rig.deltas[l] - rig.deltas[r]).norm(), 0.1 * rig.deltas[l].norm()) << left;
    EXPECT_GT((rig.deltas[l] + rig.deltas[r]).norm(), 0.1 * rig.deltas[l].norm()) << left;
  }
}

TEST(DemoRig, PosesAreLocalAndPlausiblySized) {
  const Rig& rig = demoRig();
  for (int p = 0; p < rig.numPoses(); ++p) {
    const Eigen::VectorXd m = rig.deltas[p].rowwise().norm();
    const double peak = m.maxCoeff();
    const int moved = static_cast<int>((m.array() > 0.01 * peak).count());
    EXPECT_LT(moved, 0.4 * rig.numVertices()) << rig.poseNames[p] << " moves " << moved << " vertices";
    EXPECT_GT(moved, 20) << rig.poseNames[p];
    // Between a millimetre and a few centimetres: facial motion, not noise and not a broken pose.
    EXPECT_GT(peak, 0.1) << rig.poseNames[p];
    EXPECT_LT(peak, 3.5) << rig.poseNames[p];
  }
  // A one-sided pose stays (almost entirely) on its side.
  for (const auto& name : rig.poseNames) {
    if (name.size() < 3 || name.compare(name.size() - 2, 2, "_L") != 0) continue;
    const Eigen::MatrixXd& d = rig.deltas[rig.poseIndex(name)];
    double leftSide = 0.0, rightSide = 0.0;
    for (int v = 0; v < rig.numVertices(); ++v)
      (rig.neutral(v, 0) >= 0.0 ? leftSide : rightSide) += d.row(v).squaredNorm();
    EXPECT_GT(leftSide, 9.0 * rightSide) << name;
  }
}

TEST(DemoRig, PosesMoveTheRightThingsTheRightWay) {
  const Rig& rig = demoRig();
  auto delta = [&](const char* name) -> const Eigen::MatrixXd& {
    const int p = rig.poseIndex(name);
    EXPECT_GE(p, 0) << name;
    return rig.deltas[p];
  };
  // The mouth is a slit: pairs of coincident vertices (upper and lower lip) that jawOpen pulls apart. The lower one
  // moves down about two centimetres, the upper one stays.
  const Eigen::MatrixXd& open = delta("jawOpen");
  int seamPairs = 0;
  double lowerDrop = 0.0, upperMove = 0.0;
  for (int a = 0; a < rig.numVertices(); ++a)
    for (int b = a + 1; b < std::min(rig.numVertices(), a + 6000); ++b)
      if ((rig.neutral.row(a) - rig.neutral.row(b)).norm() < 1e-9 && std::abs(rig.neutral(a, 0)) < 0.5) {
        ++seamPairs;
        const int lower = open(a, 1) < open(b, 1) ? a : b, upper = lower == a ? b : a;
        lowerDrop = std::max(lowerDrop, -open(lower, 1));
        upperMove = std::max(upperMove, open.row(upper).norm());
      }
  EXPECT_GE(seamPairs, 1) << "no lip seam at the middle of the mouth";
  EXPECT_GT(lowerDrop, 1.5);
  EXPECT_LT(lowerDrop, 3.0);
  EXPECT_LT(upperMove, 1e-6) << "jawOpen must not move the upper lip";
  // The chin turns down and back about a hinge near the ears by 10-25 degrees.
  int chin = 0;
  open.rowwise().norm().maxCoeff(&chin);
  EXPECT_LT(open(chin, 1), -1.5);
  EXPECT_LT(open(chin, 2), 0.0);
  {
    const Eigen::Vector3d p = rig.neutral.row(chin).transpose(), q = p + open.row(chin).transpose();
    const Eigen::Vector2d hinge(-1.5, -0.5);  // (y, z) of the rig's hinge axis
    const double a0 = std::atan2(p.y() - hinge.x(), p.z() - hinge.y()),
                 a1 = std::atan2(q.y() - hinge.x(), q.z() - hinge.y());
    EXPECT_GT((a0 - a1) * 180.0 / M_PI, 10.0);
    EXPECT_LT((a0 - a1) * 180.0 / M_PI, 25.0);
  }
  // mouthClose (ARKit: lip closure independent of the jaw) cancels jawOpen's lip gap at equal weight.
  {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.numPoses());
    w[rig.poseIndex("jawOpen")] = 0.6;
    w[rig.poseIndex("mouthClose")] = 0.6;
    const Eigen::MatrixXd sealed = rig.evaluate(w);
    double gap = 0.0;
    for (int a = 0; a < rig.numVertices(); ++a)
      for (int b = a + 1; b < rig.numVertices(); ++b)
        if ((rig.neutral.row(a) - rig.neutral.row(b)).norm() < 1e-9)
          gap = std::max(gap, (sealed.row(a) - sealed.row(b)).norm());
    EXPECT_LT(gap, 1e-6);
  }
  // A smile pulls the left mouth corner up and back by about a centimetre.
  {
    const Eigen::MatrixXd& smile = delta("mouthSmile_L");
    int corner = 0;
    smile.rowwise().norm().maxCoeff(&corner);
    EXPECT_GT(rig.neutral(corner, 0), 1.5);
    EXPECT_GT(smile(corner, 1), 0.4);
    EXPECT_LT(smile(corner, 2), 0.0);
    EXPECT_GT(smile.row(corner).norm(), 0.6);
    EXPECT_LT(smile.row(corner).norm(), 1.5);
  }
  // A blink brings the upper lid down onto the lower one: vertex pairs that are apart in the neutral (the two lid
  // margins) coincide in eyeBlink_L.
  {
    const Eigen::MatrixXd& blink = delta("eyeBlink_L");
    const Eigen::MatrixXd closed = rig.neutral + blink;
    int closedPairs = 0;
    double widest = 0.0;
    for (int a = 0; a < rig.numVertices(); ++a) {
      if (blink.row(a).norm() < 0.2) continue;
      for (int b = 0; b < rig.numVertices(); ++b) {
        if (b == a || (closed.row(a) - closed.row(b)).norm() > 1e-6) continue;
        ++closedPairs;
        widest = std::max(widest, (rig.neutral.row(a) - rig.neutral.row(b)).norm());
      }
    }
    EXPECT_GE(closedPairs, 6);
    EXPECT_GT(widest, 0.6) << "the neutral eye is open about a centimetre";
    int lid = 0;
    blink.rowwise().norm().maxCoeff(&lid);
    EXPECT_LT(blink(lid, 1), -0.4) << "the upper lid moves down";
  }
  // jawLeft and mouthLeft move towards the character's left (+x); the jaw swings about the left condyle, so the
  // right side of the jaw comes forward.
  {
    const Eigen::MatrixXd& jaw = delta("jawLeft");
    int chin = 0;
    open.rowwise().norm().maxCoeff(&chin);
    EXPECT_GT(jaw(chin, 0), 0.4);
    double rightForward = 0.0, leftForward = 0.0;
    for (int v = 0; v < rig.numVertices(); ++v)
      if (rig.neutral(v, 2) < 3.0) (rig.neutral(v, 0) < 0.0 ? rightForward : leftForward) += jaw(v, 2);
    EXPECT_GT(rightForward, 0.0);
    EXPECT_GT(rightForward, std::abs(leftForward));
    const Eigen::MatrixXd& mouth = delta("mouthLeft");
    int lip = 0;
    mouth.rowwise().norm().maxCoeff(&lip);
    EXPECT_GT(mouth(lip, 0), 0.4);
  }
  // Brows go up and down.
  {
    const Eigen::MatrixXd& up = delta("browInnerUp_L");
    const Eigen::MatrixXd& down = delta("browDown_L");
    int a = 0, b = 0;
    up.rowwise().norm().maxCoeff(&a);
    down.rowwise().norm().maxCoeff(&b);
    EXPECT_GT(up(a, 1), 0.4);
    EXPECT_LT(down(b, 1), -0.25);
  }
}

TEST(DemoRig, PosesAreLinearlyIndependent) {
  // Gram matrix of the unit-normalised flattened deltas (cosine similarities). Its condition number is
  // (sigma_max / sigma_min)^2 of the pose basis: measured 286 for the default rig (sigma ratio ~17). The weakest
  // direction is a combination of the four rigid jaw motions (jawOpen, jawLeft, jawRight, jawForward share one weight
  // map and differ only in their axis). Below 1000 (sigma ratio < 32) least squares on this basis stays well posed; a
  // near-duplicate or a negated pose (mouthRight = -mouthLeft, tried and fixed) drives it past 1e4.
  const Rig& rig = demoRig();
  const int n = rig.numPoses();
  Eigen::MatrixXd D(3 * rig.numVertices(), n);
  for (int p = 0; p < n; ++p) D.col(p) = flattened(rig.deltas[p]).normalized();
  const Eigen::MatrixXd G = D.transpose() * D;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G);
  const double condition = eig.eigenvalues()(n - 1) / eig.eigenvalues()(0);
  EXPECT_GT(eig.eigenvalues()(0), 0.0);
  EXPECT_LT(condition, 1000.0);
  // No two poses are near-duplicates (or negatives) of each other; the closest pair is mouthLeft/mouthRight (0.93).
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < a; ++b) EXPECT_LT(std::abs(G(a, b)), 0.96) << rig.poseNames[a] << " vs " << rig.poseNames[b];
}

TEST(DemoRig, OptionsAreHonoured) {
  DemoRigOptions metres;
  metres.scale = 0.01;
  const Rig m = makeDemoRig(metres);
  ASSERT_EQ(m.numVertices(), demoRig().numVertices());
  EXPECT_NEAR((m.neutral - 0.01 * demoRig().neutral).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR((m.deltas[0] - 0.01 * demoRig().deltas[0]).cwiseAbs().maxCoeff(), 0.0, 1e-12);

  DemoRigOptions bare;
  bare.eyeballs = false;
  bare.mouthInterior = false;
  bare.skinColumns = 61;  // rounded up to an even count
  bare.skinRings = 50;
  const Rig b = makeDemoRig(bare);
  EXPECT_NO_THROW(b.validate("bare demo"));
  EXPECT_EQ(b.numPoses(), demoRig().numPoses());
  EXPECT_LT(b.numVertices(), demoRig().numVertices());
  EXPECT_GE(b.numVertices(), 62 * 50);
  const auto mirror = mirrorCandidates(b, 1e-9);
  for (int v = 0; v < b.numVertices(); ++v) ASSERT_FALSE(mirror[v].empty()) << v;

  DemoRigOptions soft;
  soft.poseStrength = 0.5;
  const Rig s = makeDemoRig(soft);
  EXPECT_NEAR((s.deltas[3] - 0.5 * demoRig().deltas[3]).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(DemoRig, SavesAsAFolderWithANeutralAndLoadsBack) {
  test::TempDir dir("blendmap-demo-rig");
  const Rig& rig = demoRig();
  saveRig(rig, dir.str("rig"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "rig" / "neutral.obj"));
  const Rig back = loadRig(dir.str("rig"));
  EXPECT_EQ(back.numVertices(), rig.numVertices());
  EXPECT_EQ(back.numPoses(), rig.numPoses());
  EXPECT_EQ(back.faceIndices, rig.faceIndices);
  const int p = back.poseIndex("jawOpen");
  ASSERT_GE(p, 0);
  EXPECT_LT((back.deltas[p] - rig.deltas[rig.poseIndex("jawOpen")]).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(DemoPerformance, ShapeRangeLeadInAndCoverage) {
  const Rig& rig = demoRig();
  const Eigen::MatrixXd w = makeDemoPerformance(rig);
  ASSERT_EQ(w.rows(), 660);
  ASSERT_EQ(w.cols(), rig.numPoses());
  EXPECT_GE(w.rows(), 600);
  EXPECT_GE(w.minCoeff(), 0.0);
  EXPECT_LE(w.maxCoeff(), 1.0);
  EXPECT_EQ(w.topRows(30).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(w.row(30 + 20).maxCoeff(), 0.0) << "the performance starts right after the lead-in";
  for (int p = 0; p < rig.numPoses(); ++p) EXPECT_GT(w.col(p).maxCoeff(), 0.1) << rig.poseNames[p] << " is never used";
  // Mostly a few poses at once, some at partial weight; smooth from frame to frame (blinks are the fastest).
  std::vector<int> active;
  for (int f = 30; f < w.rows(); ++f) active.push_back(static_cast<int>((w.row(f).array() > 0.05).count()));
  std::sort(active.begin(), active.end());
  const int median = active[active.size() / 2];
  EXPECT_GE(median, 2);
  EXPECT_LE(median, 6);
  EXPECT_GE(active.back(), 6);
  const int partial = static_cast<int>((w.array() > 0.1 && w.array() < 0.9).count());
  EXPECT_GT(partial, w.rows());
  EXPECT_LT((w.bottomRows(w.rows() - 1) - w.topRows(w.rows() - 1)).cwiseAbs().maxCoeff(), 0.4);
  // Blinks every few seconds.
  const Eigen::VectorXd blink = w.col(rig.poseIndex("eyeBlink_R"));
  int blinks = 0;
  for (int f = 1; f < blink.size(); ++f)
    if (blink[f] >= 0.9 && blink[f - 1] < 0.9) ++blinks;
  EXPECT_GE(blinks, 3);
  // Deterministic.
  EXPECT_TRUE(w.cwiseEqual(makeDemoPerformance(rig)).all());
}

TEST(DemoPerformance, LengthsLeadInAndFrameRate) {
  const Rig& rig = demoRig();
  EXPECT_EQ(makeDemoPerformance(rig, 0).size(), 0);
  const Eigen::MatrixXd shortTake = makeDemoPerformance(rig, 200, 30.0, 10);
  ASSERT_EQ(shortTake.rows(), 200);
  EXPECT_EQ(shortTake.topRows(10).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(shortTake.bottomRows(190).maxCoeff(), 0.5);
  EXPECT_LE(shortTake.maxCoeff(), 1.0);
  // A take longer than the script loops it, mirrored left/right on the second pass.
  const int lead = 30, pass = 630;  // 10.5 s at 60 fps
  const Eigen::MatrixXd longTake = makeDemoPerformance(rig, lead + 2 * pass, 60.0, lead);
  const int l = rig.poseIndex("mouthSmile_L"), r = rig.poseIndex("mouthSmile_R");
  double worst = 0.0;
  for (int f = lead; f < lead + pass; ++f) {
    worst = std::max(worst, std::abs(longTake(f, l) - longTake(f + pass, r)));
    worst = std::max(worst, std::abs(longTake(f, r) - longTake(f + pass, l)));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(longTake.col(l).segment(lead, pass).maxCoeff(), 0.5);
}

TEST(DemoPerformance, DrivesOtherRigsByNameAndSkipsUnknownPoses) {
  Rig other;
  other.neutral = Eigen::MatrixXd::Zero(3, 3);
  other.poseNames = {"somethingElse", "jawOpen", "eyeBlink_L"};
  other.deltas.assign(3, Eigen::MatrixXd::Zero(3, 3));
  const Eigen::MatrixXd w = makeDemoPerformance(other);
  ASSERT_EQ(w.cols(), 3);
  EXPECT_EQ(w.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(w.col(1).maxCoeff(), 0.3);
  EXPECT_GT(w.col(2).maxCoeff(), 0.9);
  // The same script as on the demo rig for the poses both have.
  const Eigen::MatrixXd full = makeDemoPerformance(demoRig());
  EXPECT_TRUE(w.col(1).cwiseEqual(full.col(demoRig().poseIndex("jawOpen"))).all());
}

}  // namespace
}  // namespace blendmap::core
