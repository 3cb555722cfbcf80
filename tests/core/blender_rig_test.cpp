// Rigs made by a real client (issue 12): Debian's Blender builds a shape-key object from the tiny OBJ rig as a user
// would and exports it with its own glTF add-on (tests/support/blender/make_rig.py), smooth and flat shaded (flat
// splits every vertex per face). We load each .glb as a rig: after the weld it must be the OBJ rig (vertex count,
// pose names, every neutral and pose position within float32 rounding), and a retarget on it with a map by position
// must give the pose sets, rig curves and marker RMS (within float rounding) of the same retarget on our own .glb
// export of the rig. Not of the OBJ folder itself: a glTF holds float32, and the tiny rig is a regular grid full of
// exact distance ties, which float32 rounding breaks differently (its k-NN graph has 89 edges from the OBJs, 87 from
// any .glb), so the feature graph and the labels legitimately change. Skips, saying why, without `blender`.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/formats/rig_io.h"
#include "core/util/format.h"
#include "core/util/json.h"
#include "support/rig_compare.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap {
namespace {

using test::runCli;
using test::runCommand;

const char* const kNoBlender =
    "blender is not installed (apt-get install blender python3-numpy, or scripts/install-deps.sh)";

bool haveBlender() {
  return runCommand("command -v blender >/dev/null 2>&1").exitCode == 0;
}

// Blender makes `out` (.glb or .fbx) from the OBJ rig folder with tests/support/blender/make_rig.py.
test::CommandResult makeBlenderRig(const std::string& objRig, const std::string& out, const std::string& shading) {
  return runCommand("blender -b --factory-startup --python-exit-code 1 --python '" + test::sourceDir() +
                    "/tests/support/blender/make_rig.py' -- '" + objRig + "' '" + out + "' " + shading + " 2>&1");
}

// labels.csv rows as (frame, marker, pose_a, pose_b): the vertex column dropped (the .glb's vertex order is
// Blender's).
struct Labels {
  std::vector<std::string> sets;
};
Labels readLabels(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  Labels out;
  while (std::getline(in, line)) {
    std::stringstream l(line);
    std::vector<std::string> cells;
    std::string cell;
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    if (cells.size() < 8) continue;
    out.sets.push_back(cells[0] + "," + cells[1] + "," + cells[3] + "," + cells[4]);
  }
  return out;
}

TEST(BlenderRig, BlendersGlbExportsLoadAsTheObjRigAndRetargetTheSame) {
  if (!haveBlender()) GTEST_SKIP() << kNoBlender;
  test::TempDir dir{"blendmap-blender-rig"};
  const std::string objRig = test::writeTinyRig(dir.str("rig"));
  const core::Rig obj = core::loadRig(objRig);
  // The take with markers renamed M<v...>, a vertex map for the OBJ rig and a map by position for the .glb.
  const std::string raw = test::writeTinyTake(dir.str("raw.csv"), 20);
  std::ifstream in(raw);
  std::ofstream take(dir.str("take.csv"));
  std::string line, vertexMap = "marker,vertex\n", positionMap = "marker,x,y,z\n";
  std::getline(in, line);
  take << line << "\n";
  std::vector<std::string> seen;
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = line.find(',', a + 1);
    const std::string name = line.substr(a + 1, b - a - 1);
    take << line.substr(0, a + 1) << "M" << line.substr(a + 1) << "\n";
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
    seen.push_back(name);
    const int v = std::stoi(name.substr(1));
    vertexMap += "M" + name + "," + std::to_string(v) + "\n";
    const Eigen::RowVector3d p = obj.neutral.row(v);
    positionMap += "M" + name + "," + core::fmt("%.17g", p[0]) + "," + core::fmt("%.17g", p[1]) + "," +
                   core::fmt("%.17g", p[2]) + "\n";
  }
  take.close();
  std::ofstream(dir.str("vertex_map.csv")) << vertexMap;
  std::ofstream(dir.str("position_map.csv")) << positionMap;
  auto r = runCli("retarget --rig '" + objRig + "' --take '" + dir.str("take.csv") + "' --map '" +
                  dir.str("vertex_map.csv") + "' --export glb --rig-unit m --out '" + dir.str("out-obj") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runCli("retarget --rig '" + dir.str("out-obj/result.glb") + "' --take '" + dir.str("take.csv") + "' --map '" +
             dir.str("position_map.csv") + "' --out '" + dir.str("out-ours") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Labels ours = readLabels(dir.str("out-ours/labels.csv"));
  ASSERT_FALSE(ours.sets.empty());

  for (const std::string shading : {"smooth", "flat"}) {
    SCOPED_TRACE(shading);
    const std::string glb = dir.str("face_" + shading + ".glb");
    r = makeBlenderRig(objRig, glb, shading);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const core::Rig rig = core::loadRig(glb);
    EXPECT_EQ(rig.poseNames, obj.poseNames);
    EXPECT_EQ(rig.numVertices(), obj.numVertices()) << rig.weldedVertices << " welded";
    if (shading == "flat") {
      EXPECT_GT(rig.weldedVertices, 0) << "flat shading splits vertices per face";
    }
    const double worst = test::worstNearestVertexMismatch(obj, rig);
    EXPECT_LT(worst, 1e-5 * obj.diagonal()) << "positions and axes survive Blender's export";
    const std::string out = dir.str("out-" + shading);
    r = runCli("retarget --rig '" + glb + "' --take '" + dir.str("take.csv") + "' --map '" +
               dir.str("position_map.csv") + "' --out '" + out + "' --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const Labels theirs = readLabels(out + "/labels.csv");
    EXPECT_EQ(theirs.sets, ours.sets);
    // Weights are compared through what they make: a pose that does not move a patch makes its weight and w0
    // interchangeable there (the patch QP has no unique minimiser), so rows may split them differently. The rig
    // curves (a fit to the blended mesh) and the marker RMS must agree.
    const std::string curves = test::slurp(out + "/curves.csv"),
                      oursCurves = test::slurp(dir.str("out-ours/curves.csv"));
    std::stringstream a(curves), b(oursCurves);
    std::string la, lb, ca, cb;
    double worstCurve = 0;
    std::getline(a, la), std::getline(b, lb);
    EXPECT_EQ(la, lb) << "the same poses";
    while (std::getline(a, la) && std::getline(b, lb)) {
      std::stringstream ra(la), rb(lb);
      while (std::getline(ra, ca, ',') && std::getline(rb, cb, ','))
        worstCurve = std::max(worstCurve, std::abs(std::stod(ca) - std::stod(cb)));
    }
    EXPECT_LT(worstCurve, 1e-4) << "rig curves of the same solve, up to float rounding";
    const auto metric = [](const std::string& report) {
      return core::Json::parseFile(report).find("metrics")->find("marker_rms")->asNumber();
    };
    EXPECT_NEAR(metric(out + "/report.json"), metric(dir.str("out-ours/report.json")), 1e-6);
  }
}

// The same rig through Blender's FBX exporter: blend shapes as assimp anim meshes. Blender's default FBX export is in
// centimetres (1 Blender unit = 1 m = 100 cm, baked into the node's scale), so the rig arrives 100x the OBJ's; the
// geometry must otherwise be the OBJ rig's, and a take in the OBJ's units must retarget on it (alignment's
// similarity takes the scale).
TEST(BlenderRig, BlendersFbxExportsLoadAsTheObjRigInCentimetres) {
  if (!haveBlender()) GTEST_SKIP() << kNoBlender;
  test::TempDir dir{"blendmap-blender-fbx"};
  const std::string objRig = test::writeTinyRig(dir.str("rig"));
  const core::Rig obj = core::loadRig(objRig);
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 20);
  for (const std::string shading : {"smooth", "flat"}) {
    SCOPED_TRACE(shading);
    const std::string fbx = dir.str("face_" + shading + ".fbx");
    auto r = makeBlenderRig(objRig, fbx, shading);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    core::Rig rig = core::loadRig(fbx);
    EXPECT_EQ(rig.poseNames, obj.poseNames);
    EXPECT_EQ(rig.numVertices(), obj.numVertices()) << rig.weldedVertices << " welded";
    rig.neutral /= 100.0;
    for (Eigen::MatrixXd& d : rig.deltas) d /= 100.0;
    EXPECT_LT(test::worstNearestVertexMismatch(obj, rig), 1e-5 * obj.diagonal()) << "the OBJ rig, in centimetres";
    // The tiny take's markers are v<index> of the OBJ rig; FBX vertex order is the exporter's, so this only checks
    // that a take runs on an FBX rig end to end (the scale is the similarity's).
    r = runCli("retarget --rig '" + fbx + "' --take '" + take + "' --out '" + dir.str("out-" + shading) + "'");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("align   scale 100"), std::string::npos) << r.output;
  }
  const std::string junk = dir.write("junk.fbx", "; not an FBX file\n");
  EXPECT_NE(test::errorOf([&] { core::loadRig(junk); }).find("junk.fbx: not a readable FBX file"), std::string::npos);
}

}  // namespace
}  // namespace blendmap
