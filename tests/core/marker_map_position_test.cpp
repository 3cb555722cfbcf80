// Marker maps by position and `blendmap map convert` (issue 12). Oracles: points placed by hand next to known
// vertices of the tiny rig; a retarget with a map by position against the same take with the vertex map (the labels
// must be byte-identical); and a map carried onto our own .glb export of the rig, checked by the vertices' positions.

#include <gtest/gtest.h>

#include <fstream>

#include "core/formats/marker_map.h"
#include "core/formats/rig_io.h"
#include "core/util/format.h"
#include "core/util/json.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {

using test::runCli;

TEST(MarkerMapByPosition, PointsSnapToTheNearestVertexAndSayHowFar) {
  test::TempDir dir("blendmap-map-pos");
  const Rig rig = loadRig(test::writeTinyRig(dir.str("rig")));
  const Eigen::RowVector3d a = rig.neutral.row(17), b = rig.neutral.row(40);
  const std::string path = dir.write(
      "map.csv", "marker,x,y,z\nA," + fmt("%.17g", a[0] + 0.01) + "," + fmt("%.17g", a[1]) + "," + fmt("%.17g", a[2]) +
                     "\nB," + fmt("%.17g", b[0]) + "," + fmt("%.17g", b[1]) + "," + fmt("%.17g", b[2]) + "\n");
  const MarkerMap map = readMarkerMap(path, rig.numVertices(), &rig.neutral);
  EXPECT_TRUE(map.byPosition);
  EXPECT_EQ(map.vertices, (std::vector<int>{17, 40}));
  EXPECT_NEAR(map.snapDistance[0], 0.01, 1e-12);
  EXPECT_EQ(map.snapDistance[1], 0.0);
  EXPECT_NE(test::errorOf([&] { readMarkerMap(path, rig.numVertices()); }).find("needs the rig"), std::string::npos);
  const std::string bad = dir.write("bad.csv", "marker,x,y,z\nA,1,nan,0\n");
  EXPECT_NE(test::errorOf([&] { readMarkerMap(bad, rig.numVertices(), &rig.neutral); }).find("bad.csv:2"),
            std::string::npos);
}

// The tiny take's markers are v<index>; the same markers as a vertex map and as a map by position.
void writeMaps(const Rig& rig, const std::string& take, const std::string& byVertex, const std::string& byPosition) {
  std::ifstream in(take);
  std::string line, vertexText = "marker,vertex\n", positionText = "marker,x,y,z\n";
  std::getline(in, line);
  std::vector<std::string> seen;
  while (std::getline(in, line)) {
    const std::string name = line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1);
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
    seen.push_back(name);
    const int v = std::stoi(name.substr(1));
    vertexText += "M" + name + "," + std::to_string(v) + "\n";
    const Eigen::RowVector3d p = rig.neutral.row(v);
    positionText += "M" + name + "," + fmt("%.17g", p[0]) + "," + fmt("%.17g", p[1]) + "," + fmt("%.17g", p[2]) + "\n";
  }
  std::ofstream(byVertex) << vertexText;
  std::ofstream(byPosition) << positionText;
}

TEST(MarkerMapByPosition, ARetargetWithAPositionMapEqualsOneWithTheVertexMap) {
  test::TempDir dir("blendmap-map-pos-run");
  const std::string rigPath = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("raw.csv"), 20);
  const Rig rig = loadRig(rigPath);
  // Rename the markers M<v...> so neither run can fall back on v<index> names.
  {
    std::ifstream in(take);
    std::ofstream out(dir.str("take.csv"));
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    while (std::getline(in, line))
      out << line.substr(0, line.find(',') + 1) << "M" << line.substr(line.find(',') + 1) << "\n";
  }
  writeMaps(rig, take, dir.str("vertex.csv"), dir.str("position.csv"));
  auto r = runCli("retarget --rig '" + rigPath + "' --take '" + dir.str("take.csv") + "' --map '" +
                  dir.str("vertex.csv") + "' --out '" + dir.str("a") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runCli("retarget --rig '" + rigPath + "' --take '" + dir.str("take.csv") + "' --map '" + dir.str("position.csv") +
             "' --out '" + dir.str("b") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("markers by position, snapped to the nearest vertex: median 0, largest 0"), std::string::npos)
      << r.output;
  EXPECT_EQ(test::slurp(dir.str("a/labels.csv")), test::slurp(dir.str("b/labels.csv")));
  // report.json states the map and, by position, how far markers snapped.
  const Json a = Json::parseFile(dir.str("a/report.json")), b = Json::parseFile(dir.str("b/report.json"));
  EXPECT_FALSE(a.find("map")->find("by_position")->asBool());
  EXPECT_EQ(a.find("map")->find("source")->asString(), dir.str("vertex.csv"));
  EXPECT_TRUE(b.find("map")->find("by_position")->asBool());
  EXPECT_EQ(b.find("map")->find("snap_distance_max")->asNumber(), 0.0);
  EXPECT_EQ(b.find("map")->find("markers")->asNumber(), 25);
}

TEST(MapConvert, CarriesAMapOntoAnotherExportOfTheFaceByPosition) {
  test::TempDir dir("blendmap-map-convert");
  const std::string rigPath = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 10);
  const Rig rig = loadRig(rigPath);
  writeMaps(rig, take, dir.str("vertex.csv"), dir.str("position.csv"));
  auto r = runCli("retarget --rig '" + rigPath + "' --take '" + take + "' --export glb --rig-unit m --out '" +
                  dir.str("out") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string glb = dir.str("out/result.glb");
  r = runCli("map convert --from-rig '" + rigPath + "' --to-rig '" + glb + "' --map '" + dir.str("vertex.csv") +
             "' --out '" + dir.str("glb_map.csv") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("the largest move"), std::string::npos) << r.output;
  const Rig onGlb = loadRig(glb);
  const MarkerMap before = readMarkerMap(dir.str("vertex.csv"), rig.numVertices());
  const MarkerMap after = readMarkerMap(dir.str("glb_map.csv"), onGlb.numVertices());
  ASSERT_EQ(after.markers, before.markers);
  for (size_t i = 0; i < before.markers.size(); ++i)
    EXPECT_LT((onGlb.neutral.row(after.vertices[i]) - rig.neutral.row(before.vertices[i])).norm(), 1e-5)
        << before.markers[i];
  // --positions writes points, which read back by position onto the same vertices.
  r = runCli("map convert --from-rig '" + rigPath + "' --to-rig '" + glb + "' --map '" + dir.str("position.csv") +
             "' --positions --out '" + dir.str("glb_points.csv") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(readMarkerMap(dir.str("glb_points.csv"), onGlb.numVertices(), &onGlb.neutral).vertices, after.vertices);
  // Another face (here: the rig in centimetres read as metres) is refused, and nothing is written.
  r = runCli("retarget --rig '" + rigPath + "' --take '" + take + "' --export glb --rig-unit cm --out '" +
             dir.str("out_cm") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runCli("map convert --from-rig '" + rigPath + "' --to-rig '" + dir.str("out_cm/result.glb") + "' --map '" +
             dir.str("vertex.csv") + "' --out '" + dir.str("wrong.csv") + "'");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("not the same face"), std::string::npos) << r.output;
  EXPECT_FALSE(std::ifstream(dir.str("wrong.csv")).good());
  r = runCli("map frobnicate");
  EXPECT_EQ(r.exitCode, 2) << r.output;
}

}  // namespace
}  // namespace blendmap::core
