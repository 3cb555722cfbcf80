// fit-map on a synthetic rig with a known transform, and the map editing functions the studio uses.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>

#include "core/align/map_fit.h"
#include "core/formats/marker_map_edit.h"
#include "core/util/error.h"
#include "support/test_support.h"

using namespace blendmap::core;

namespace {

Rig curvedSheet() {
  Rig rig;
  const int n = 12;
  rig.neutral.resize(n * n, 3);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      rig.neutral.row(r * n + c) << c, r, 0.08 * ((r - 5.5) * (r - 5.5) + (c - 5.5) * (c - 5.5));
  for (int p = 0; p < 2; ++p) {
    rig.poseNames.push_back("p" + std::to_string(p));
    rig.deltas.push_back(Eigen::MatrixXd::Constant(n * n, 3, 0.1 * (p + 1)));
  }
  return rig;
}

TEST(MapFit, RecoversVerticesAndTransformOfAKnownSimilarity) {
  const Rig rig = curvedSheet();
  // The take: markers at known vertices, moved by x_take = s R^T (x_rig - t) / ... (the inverse of a similarity).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1.0, 0.3).normalized()).toRotationMatrix();
  const double s = 2.5;  // the take is in units 2.5 times smaller than the rig's
  const Eigen::Vector3d t(3.0, -1.0, 7.0);
  const std::vector<int> truth = {14, 20, 30, 52, 77, 90, 101, 118, 125, 131};
  Take take;
  take.source = "synthetic";
  take.frameNumbers = {0};
  Eigen::MatrixXd P(truth.size(), 3);
  for (size_t m = 0; m < truth.size(); ++m) {
    take.markerNames.push_back("m" + std::to_string(m));
    const Eigen::Vector3d x = rig.neutral.row(truth[m]).transpose();
    // x_rig = s R x_take + t  =>  x_take = R^T (x_rig - t) / s, plus a small offset off the vertex.
    P.row(m) = (R.transpose() * (x - t) / s + Eigen::Vector3d(0.01, -0.01, 0.005)).transpose();
  }
  take.positions = {P};
  MapFitOptions o;
  o.landmarks = {{"m0", truth[0]}, {"m3", truth[3]}, {"m6", truth[6]}, {"m9", truth[9]}};
  const MapFitResult r = fitMarkerMap(take, rig, o);
  ASSERT_EQ(r.map.markers.size(), truth.size());
  for (size_t m = 0; m < truth.size(); ++m) EXPECT_EQ(r.map.vertices[m], truth[m]) << m;
  EXPECT_NEAR(r.scale, s, 0.02);
  EXPECT_LE((r.rotation - R).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LE(r.landmarkRms, 0.1);
  // Candidates restrict the snap: exclude a true vertex and its marker goes to another one.
  o.candidates.clear();
  for (int v = 0; v < rig.numVertices(); ++v)
    if (v != truth[4]) o.candidates.push_back(v);
  o.refineIterations = 2;
  const MapFitResult r2 = fitMarkerMap(take, rig, o);
  EXPECT_NE(r2.map.vertices[4], truth[4]);
  EXPECT_EQ(r2.map.vertices[5], truth[5]);
  // Too few landmarks, unknown markers and collinear landmarks are errors.
  MapFitOptions bad;
  bad.landmarks = {{"m0", 1}, {"m1", 2}};
  EXPECT_THROW(fitMarkerMap(take, rig, bad), Error);
  bad.landmarks = {{"m0", 1}, {"m1", 2}, {"nope", 3}};
  EXPECT_THROW(fitMarkerMap(take, rig, bad), Error);
  // Three markers spread over the face but all given the same vertex (found by fuzz_landmarks: the similarity was
  // undetermined, the aligned markers NaN, and the snap indexed vertex -1).
  bad.landmarks = {{"m0", truth[0]}, {"m3", truth[0]}, {"m5", truth[0]}};
  EXPECT_EQ(blendmap::test::errorOf([&] { fitMarkerMap(take, rig, bad); }),
            "the landmark vertices coincide or are (nearly) collinear on the rig; give each landmark its own vertex, "
            "spread over the face");
}

TEST(MapFit, LandmarkListsByVertexOrByLandmarkNumber) {
  blendmap::test::TempDir dir("blendmap-mapfit");
  std::ofstream(dir.str("a.csv")) << "# comment\nmarker,landmark,where\nA,2,chin\nB,0,nose\n";
  const auto l = readMapLandmarks(dir.str("a.csv"), {7, 8, 9}, 100);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].vertex, 9);
  EXPECT_EQ(l[1].vertex, 7);
  std::ofstream(dir.str("b.csv")) << "marker,vertex\nA,5\n";
  EXPECT_EQ(readMapLandmarks(dir.str("b.csv"), {}, 100)[0].vertex, 5);
  std::ofstream(dir.str("c.csv")) << "marker,landmark\nA,5\n";
  EXPECT_THROW(readMapLandmarks(dir.str("c.csv"), {1, 2}, 100), Error);
}

TEST(MarkerMapEdit, SetRemoveSaveLoadRoundTrip) {
  blendmap::test::TempDir dir("blendmap-mapedit");
  MarkerMap map;
  setMarkerVertex(map, "Chin", 12, 100);
  setMarkerVertex(map, "Nose", 40, 100);
  setMarkerVertex(map, "Chin", 13, 100);  // a correction replaces
  EXPECT_THROW(setMarkerVertex(map, "Bad", 100, 100), Error);
  EXPECT_THROW(setMarkerVertex(map, "a,b", 1, 100), Error);
  saveMarkerMap(map, dir.str("m.csv"), "edited\nby a test");
  MarkerMap back = loadMarkerMap(dir.str("m.csv"), 100);
  ASSERT_EQ(back.markers.size(), 2u);
  EXPECT_EQ(back.vertices[back.find("Chin")], 13);
  EXPECT_TRUE(removeMarker(back, "Nose"));
  EXPECT_FALSE(removeMarker(back, "Nose"));
  EXPECT_EQ(back.markers.size(), 1u);
}

}  // namespace
