// The .glb of `blendmap export` opened by a real client: Debian's Blender (3.4, its own glTF add-on) imports it in
// the background (tests/support/blender/read_glb.py) and reports the shape keys and their keyframes, which must be
// the rig's pose names and, at every frame, the weights of curves.csv; and the mesh Blender evaluates at a few frames
// must be the OBJ rig driven by those curves (vertex order, units and axes survive). Skips, saying why, without
// `blender`.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/export/retarget_folder.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/util/json.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap {
namespace {

using test::runCli;
using test::runCommand;

bool haveBlender() {
  return runCommand("command -v blender >/dev/null 2>&1").exitCode == 0;
}

TEST(BlenderImport, ShapeKeysAndKeyedValuesMatchTheCurves) {
  if (!haveBlender())
    GTEST_SKIP() << "blender is not installed (apt-get install blender python3-numpy, or scripts/install-deps.sh)";
  test::TempDir dir{"blendmap-blender"};
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 24);
  const std::string out = dir.str("out"), glb = dir.str("face.glb"), json = dir.str("blender.json");
  auto r = runCli("retarget --rig '" + rig + "' --take '" + take + "' --fps 30 --out '" + out + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runCli("export --from '" + out + "' --rig '" + rig + "' --format glb --rig-unit m --out '" + glb + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string script = test::sourceDir() + "/tests/support/blender/read_glb.py";
  r = runCommand("blender -b --factory-startup --python-exit-code 1 --python '" + script + "' -- '" + glb + "' '" +
                 json + "' 30 0,11,23");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const core::Json result = core::Json::parseFile(json);
  EXPECT_EQ(result.find("fps")->asNumber(), 30.0);
  const core::Json& objects = *result.find("objects");
  ASSERT_EQ(objects.size(), 1u) << r.output;
  const core::Json& obj = objects.asArray()[0];

  const core::Rig tiny = core::loadRig(rig);
  EXPECT_EQ(obj.find("vertices")->asNumber(), tiny.numVertices());
  std::vector<std::string> keys;
  for (const core::Json& k : obj.find("shape_keys")->asArray()) keys.push_back(k.asString());
  ASSERT_EQ(static_cast<int>(keys.size()), tiny.numPoses() + 1);  // Blender's "Basis" first
  for (int p = 0; p < tiny.numPoses(); ++p) EXPECT_EQ(keys[p + 1], tiny.poseNames[p]);

  const core::CurveTable curves = core::parseCurvesCsv(test::slurp(out + "/curves.csv"), "curves.csv");
  const core::Json& fcurves = *obj.find("curves");
  for (size_t c = 0; c < curves.poseNames.size(); ++c) {
    const core::Json* keyed = fcurves.find(curves.poseNames[c]);
    ASSERT_TRUE(keyed != nullptr) << "no animation on shape key " << curves.poseNames[c];
    ASSERT_EQ(keyed->size(), curves.frameNumbers.size()) << curves.poseNames[c];
    for (size_t f = 0; f < curves.frameNumbers.size(); ++f) {
      const core::Json& key = keyed->asArray()[f];
      EXPECT_NEAR(key.asArray()[0].asNumber(), curves.frameNumbers[f] - curves.frameNumbers[0], 1e-3)
          << curves.poseNames[c] << " key " << f;
      EXPECT_NEAR(key.asArray()[1].asNumber(), curves.values(static_cast<Eigen::Index>(f), c), 1e-6)
          << curves.poseNames[c] << " frame " << f;
    }
  }

  // The evaluated mesh: neutral + sum w delta of the OBJ rig (metres: --rig-unit m), vertex by vertex.
  const core::Json& meshes = *obj.find("meshes");
  for (int f : {0, 11, 23}) {
    const core::Json* flat = meshes.find(std::to_string(f));
    ASSERT_TRUE(flat != nullptr) << "frame " << f;
    ASSERT_EQ(flat->size(), 3u * tiny.numVertices());
    Eigen::VectorXd w(tiny.numPoses());
    for (int p = 0; p < tiny.numPoses(); ++p) {
      const auto it = std::find(curves.poseNames.begin(), curves.poseNames.end(), tiny.poseNames[p]);
      w[p] = curves.values(f, it - curves.poseNames.begin());
    }
    const Eigen::MatrixXd expected = tiny.evaluate(w);
    double worst = 0.0;
    for (int v = 0; v < tiny.numVertices(); ++v)
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::abs(flat->asArray()[3 * v + k].asNumber() - expected(v, k)));
    EXPECT_LT(worst, 1e-5 * tiny.diagonal()) << "frame " << f;
  }
}

// The local mapping as split shapes (--split features, sparse morph targets): Blender plays them back as a plain
// shape-key sum, and the mesh it evaluates must be mesh.pc2 itself, not an approximation.
TEST(BlenderImport, SplitShapesPlayBackAsTheRetargetedMesh) {
  if (!haveBlender())
    GTEST_SKIP() << "blender is not installed (apt-get install blender python3-numpy, or scripts/install-deps.sh)";
  test::TempDir dir{"blendmap-blender-split"};
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 24);
  const std::string out = dir.str("out"), json = dir.str("blender.json");
  auto r = runCli("retarget --rig '" + rig + "' --take '" + take +
                  "' --fps 30 --export glb --split features "
                  "--rig-unit m --out '" +
                  out + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string script = test::sourceDir() + "/tests/support/blender/read_glb.py";
  r = runCommand("blender -b --factory-startup --python-exit-code 1 --python '" + script + "' -- '" + out +
                 "/result.glb' '" + json + "' 30 0,11,23");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const core::Json result = core::Json::parseFile(json);
  ASSERT_EQ(result.find("objects")->size(), 1u) << r.output;
  const core::Json& obj = result.find("objects")->asArray()[0];
  const size_t keys = obj.find("shape_keys")->size();
  EXPECT_GT(keys, 7u) << "more shapes than the rig's six poses (plus Basis)";
  const std::vector<Eigen::MatrixXd> meshes = core::readPc2(out + "/mesh.pc2");
  const core::Rig tiny = core::loadRig(rig);
  for (int f : {0, 11, 23}) {
    const core::Json* flat = obj.find("meshes")->find(std::to_string(f));
    ASSERT_TRUE(flat != nullptr) << "frame " << f;
    ASSERT_EQ(flat->size(), 3u * tiny.numVertices());
    double worst = 0.0, moved = 0.0;
    for (int v = 0; v < tiny.numVertices(); ++v)
      for (int k = 0; k < 3; ++k) {
        worst = std::max(worst, std::abs(flat->asArray()[3 * v + k].asNumber() - meshes[f](v, k)));
        moved = std::max(moved, std::abs(meshes[f](v, k) - tiny.neutral(v, k)));
      }
    EXPECT_LT(worst, 1e-5) << "frame " << f;
    if (f > 0) {
      EXPECT_GT(moved, 0.05) << "frame " << f << " does not move: the check would prove nothing";
    }
  }
}

}  // namespace
}  // namespace blendmap
