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
#include <iostream>
#include <sstream>

#include "core/formats/pc2.h"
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

// The real rig the way a user's Blender hands it over (issue 12): Blender builds the shape-key object from the
// ICT-FaceKit OBJs (26,719 vertices, 57 poses) and exports .glb smooth and flat and .fbx. Each must load as the
// OBJ rig's geometry, and the worked example's take, mapped by marker positions, must retarget on it as on the OBJ
// folder. "As" at the level a user sees: the blended meshes, marker RMS and rig-curve residual agree. The loaders
// weld vertices that coincide in the neutral and every pose (what undoes an exporter's splits), and ICT-FaceKit has
// 208 such vertices of its own (mesh parts that touch), so a glTF or FBX rig is connected where the OBJ folder is
// not: its feature graph has a few more edges and near-tied features pick other pose sets. The three Blender files
// must agree with each other and with our own .glb export of the OBJ rig label for label. Skips, saying why, without
// `blender` or ../shared/data.
TEST(BlenderRig, IctFaceKitFromBlenderRetargetsAsTheObjFolder) {
  if (!haveBlender()) GTEST_SKIP() << kNoBlender;
  const std::string data = test::sharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is not here (the ICT-FaceKit rig)";
  test::TempDir dir{"blendmap-blender-ict"};
  const std::string objRig = data + "/ict-facekit";
  auto r = test::synthWorkedExample(data, dir.str("take"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string take = dir.str("take/markers.csv");
  // The map by position (points on the OBJ neutral, rig units), then the same points in the FBX's centimetres.
  r = runCli("map convert --from-rig '" + objRig + "' --to-rig '" + objRig + "' --map '" + dir.str("take/map.csv") +
             "' --positions --out '" + dir.str("positions.csv") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  {
    std::ifstream in(dir.str("positions.csv"));
    std::ofstream o(dir.str("positions_cm.csv"));
    std::string line;
    std::getline(in, line);
    o << line << "\n";
    while (std::getline(in, line)) {
      std::stringstream l(line);
      std::string name, x, y, z;
      std::getline(l, name, ','), std::getline(l, x, ','), std::getline(l, y, ','), std::getline(l, z, ',');
      o << name;
      for (const std::string* c : {&x, &y, &z}) o << core::fmt(",%.9g", 100 * std::stod(*c));
      o << "\n";
    }
  }
  auto retarget = [&](const std::string& rig, const std::string& map, const std::string& out) {
    const auto rr =
        runCli("retarget --rig '" + rig + "' --take '" + take + "' --map '" + map + "' --out '" + out + "' --quiet");
    EXPECT_EQ(rr.exitCode, 0) << rr.output;
    return core::Json::parseFile(out + "/report.json");
  };
  const core::Rig obj = core::loadRig(objRig);
  const core::Json objReport = retarget(objRig, dir.str("positions.csv"), dir.str("out-obj"));
  const std::vector<Eigen::MatrixXd> objMeshes = core::readPc2(dir.str("out-obj/mesh.pc2"));
  // Our own .glb of the OBJ rig: the reference the Blender files must match label for label.
  r = runCli("export --from '" + dir.str("out-obj") + "' --rig '" + objRig + "' --format glb --rig-unit m --out '" +
             dir.str("ours.glb") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  retarget(dir.str("ours.glb"), dir.str("positions.csv"), dir.str("out-ours"));
  const Labels ours = readLabels(dir.str("out-ours/labels.csv"));
  const auto metric = [](const core::Json& report, const char* name) {
    return report.find("metrics")->find(name)->asNumber();
  };
  for (const std::string file : {"face_smooth.glb", "face_flat.glb", "face.fbx"}) {
    SCOPED_TRACE(file);
    const bool fbx = file.find(".fbx") != std::string::npos;
    r = makeBlenderRig(objRig, dir.str(file), file.find("flat") != std::string::npos ? "flat" : "smooth");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    core::Rig rig = core::loadRig(dir.str(file));
    EXPECT_EQ(rig.poseNames, obj.poseNames);
    EXPECT_EQ(rig.numVertices(), obj.numVertices() - 208) << rig.weldedVertices << " welded";
    const double scale = fbx ? 100.0 : 1.0;  // Blender's FBX export is in centimetres of its metres
    rig.neutral /= scale;
    for (Eigen::MatrixXd& d : rig.deltas) d /= scale;
    const std::vector<int> near = test::nearestVertexMap(obj, rig);
    double worst = 0.0;
    for (int v = 0; v < obj.numVertices(); ++v) {
      worst = std::max(worst, (rig.neutral.row(near[v]) - obj.neutral.row(v)).norm());
      for (int p = 0; p < obj.numPoses(); ++p) {
        const double e = (rig.deltas[p].row(near[v]) - obj.deltas[p].row(v)).norm();
        worst = std::max(worst, e);
      }
    }
    EXPECT_LT(worst, 1e-5 * obj.diagonal()) << "positions, poses and axes survive Blender's export";

    const std::string out = dir.str("out-" + file);
    const core::Json report = retarget(dir.str(file), dir.str(fbx ? "positions_cm.csv" : "positions.csv"), out);
    const Labels theirs = readLabels(out + "/labels.csv");
    ASSERT_EQ(theirs.sets.size(), ours.sets.size());
    size_t same = 0;
    for (size_t k = 0; k < ours.sets.size(); ++k) same += theirs.sets[k] == ours.sets[k];
    EXPECT_GT(same, 0.995 * ours.sets.size()) << "pose sets as on our own .glb of the rig";
    // Against the OBJ folder: the same result where a user looks.
    EXPECT_NEAR(metric(report, "marker_rms") / scale, metric(objReport, "marker_rms"),
                0.01 * metric(objReport, "marker_rms"));
    EXPECT_NEAR(metric(report, "curve_fit_rms") / scale, metric(objReport, "curve_fit_rms"),
                0.02 * metric(objReport, "curve_fit_rms"));
    const std::vector<Eigen::MatrixXd> meshes = core::readPc2(out + "/mesh.pc2");
    ASSERT_EQ(meshes.size(), objMeshes.size());
    const std::vector<int> moving = obj.movingVertices();
    double diff = 0.0, motion = 0.0;
    for (size_t f = 0; f < meshes.size(); ++f)
      for (int v : moving) {
        diff += (meshes[f].row(near[v]) / scale - objMeshes[f].row(v)).squaredNorm();
        motion += (objMeshes[f].row(v) - obj.neutral.row(v)).squaredNorm();
      }
    EXPECT_LT(std::sqrt(diff / motion), 0.1) << "blended meshes within 10% of the motion of the OBJ folder's";
    RecordProperty(file + "_mesh_difference", core::fmt("%.4f", std::sqrt(diff / motion)));
    std::cout << file << ": " << same << " of " << ours.sets.size() << " pose sets as our .glb's; marker RMS "
              << metric(report, "marker_rms") / scale << " vs " << metric(objReport, "marker_rms")
              << " on the OBJ folder; mesh difference " << std::sqrt(diff / motion) << " of the motion\n";
  }
}

}  // namespace
}  // namespace blendmap
