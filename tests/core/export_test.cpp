// blendmap export (core/export, app/cli/cmd_export.cpp) end to end on the tiny OBJ rig: `blendmap retarget` writes
// a folder, `blendmap export` turns it into an MDD cache and a .glb, and each is read back by code that shares
// nothing with the writers (a big-endian reader written here; tinygltf's parser, where the writer only serialises)
// and compared with mesh.pc2, curves.csv and the rig's own OBJs.

#include <tiny_gltf.h>

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "core/export/retarget_folder.h"
#include "core/export/rig_unit.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/util/json.h"
#include "support/grid_rig.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap {
namespace {

namespace fs = std::filesystem;
using test::runCli;

uint32_t bigEndian(const std::string& b, size_t at) {
  const auto* p = reinterpret_cast<const unsigned char*>(b.data() + at);
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}

// A typed view of one accessor's data (tightly packed float or uint32 views, as any writer may produce).
template <class T>
std::vector<T> accessorData(const tinygltf::Model& m, int index, int components) {
  const tinygltf::Accessor& a = m.accessors.at(index);
  const tinygltf::BufferView& v = m.bufferViews.at(a.bufferView);
  const auto& b = m.buffers.at(v.buffer).data;
  std::vector<T> out(a.count * components);
  EXPECT_GE(v.byteLength, out.size() * sizeof(T));
  std::memcpy(out.data(), b.data() + v.byteOffset + a.byteOffset, out.size() * sizeof(T));
  return out;
}

class ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rig = test::writeTinyRig(dir.str("rig"));
    take = test::writeTinyTake(dir.str("take.csv"), 30);
    out = dir.str("out");
    auto r = runCli("retarget --rig '" + rig + "' --take '" + take + "' --fps 30 --out '" + out + "'");
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  test::TempDir dir{"blendmap-export"};
  std::string rig, take, out;
};

TEST_F(ExportTest, MddHoldsThePc2FramesBigEndian) {
  const std::string mdd = dir.str("face.mdd");
  auto r = runCli("export --from '" + out + "' --rig '" + rig + "' --format mdd --out '" + mdd + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::vector<Eigen::MatrixXd> pc2 = core::readPc2(out + "/mesh.pc2");
  const std::string b = test::slurp(mdd);
  ASSERT_GE(b.size(), 8u);
  const uint32_t frames = bigEndian(b, 0), points = bigEndian(b, 4);
  ASSERT_EQ(frames, pc2.size());
  ASSERT_EQ(points, static_cast<uint32_t>(pc2[0].rows()));
  ASSERT_EQ(b.size(), 8 + 4 * frames + 12ull * frames * points);
  for (uint32_t f = 0; f < frames; ++f)
    EXPECT_FLOAT_EQ(std::bit_cast<float>(bigEndian(b, 8 + 4 * f)), f / 30.0f) << "time of frame " << f;
  size_t at = 8 + 4 * frames;
  for (uint32_t f = 0; f < frames; ++f)
    for (uint32_t v = 0; v < points; ++v)
      for (int k = 0; k < 3; ++k, at += 4)
        ASSERT_EQ(std::bit_cast<float>(bigEndian(b, at)), static_cast<float>(pc2[f](v, k)))
            << "frame " << f << " point " << v;
}

TEST_F(ExportTest, GlbHasTheRigAsMorphTargetsKeyedByTheCurves) {
  const std::string glb = dir.str("face.glb");
  auto r = runCli("export --from '" + out + "' --rig '" + rig + "' --format glb --rig-unit cm --out '" + glb + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const core::Rig obj = core::loadRig(rig);
  const core::CurveTable curves = core::parseCurvesCsv(test::slurp(out + "/curves.csv"), out + "/curves.csv");

  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&m, &err, &warn, glb)) << err;
  ASSERT_EQ(m.meshes.size(), 1u);
  ASSERT_EQ(m.meshes[0].primitives.size(), 1u);
  const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
  ASSERT_EQ(static_cast<int>(prim.targets.size()), obj.numPoses());
  const tinygltf::Value& names = m.meshes[0].extras.Get("targetNames");
  ASSERT_TRUE(names.IsArray());
  ASSERT_EQ(static_cast<int>(names.ArrayLen()), obj.numPoses());
  for (int p = 0; p < obj.numPoses(); ++p) EXPECT_EQ(names.Get(p).Get<std::string>(), obj.poseNames[p]);
  // A root node whose child holds the mesh, and the animation on that child's weights.
  ASSERT_EQ(m.scenes.at(m.defaultScene < 0 ? 0 : m.defaultScene).nodes.size(), 1u);
  const tinygltf::Node& root = m.nodes.at(m.scenes[0].nodes[0]);
  ASSERT_EQ(root.children.size(), 1u);
  const int faceNode = root.children[0];
  EXPECT_EQ(m.nodes.at(faceNode).mesh, 0);
  ASSERT_EQ(m.animations.size(), 1u);
  ASSERT_EQ(m.animations[0].channels.size(), 1u);
  const tinygltf::AnimationChannel& ch = m.animations[0].channels[0];
  EXPECT_EQ(ch.target_path, "weights");
  EXPECT_EQ(ch.target_node, faceNode);
  const tinygltf::AnimationSampler& s = m.animations[0].samplers.at(ch.sampler);
  EXPECT_EQ(s.interpolation, "LINEAR");
  const std::vector<float> times = accessorData<float>(m, s.input, 1);
  const size_t nf = curves.frameNumbers.size();
  ASSERT_EQ(times.size(), nf);
  for (size_t f = 0; f < nf; ++f)
    EXPECT_FLOAT_EQ(times[f], (curves.frameNumbers[f] - curves.frameNumbers[0]) / 30.0f) << "key " << f;
  const std::vector<float> weights = accessorData<float>(m, s.output, 1);
  ASSERT_EQ(weights.size(), nf * obj.numPoses());

  // neutral + sum w * delta from the file, in metres, equals the OBJ rig driven by curves.csv (in cm) / 100.
  const std::vector<float> base = accessorData<float>(m, prim.attributes.at("POSITION"), 3);
  ASSERT_EQ(base.size(), 3u * obj.numVertices());
  std::vector<std::vector<float>> deltas;
  for (const auto& t : prim.targets) deltas.push_back(accessorData<float>(m, t.at("POSITION"), 3));
  const std::vector<uint32_t> indices = accessorData<uint32_t>(m, prim.indices, 1);
  EXPECT_EQ(indices.size() % 3, 0u);
  for (uint32_t i : indices) ASSERT_LT(i, static_cast<uint32_t>(obj.numVertices()));
  for (size_t f : {size_t(0), nf / 2, nf - 1}) {
    Eigen::VectorXd w(obj.numPoses());
    for (int p = 0; p < obj.numPoses(); ++p) {
      const int col = static_cast<int>(std::find(curves.poseNames.begin(), curves.poseNames.end(), obj.poseNames[p]) -
                                       curves.poseNames.begin());
      w[p] = curves.values(static_cast<Eigen::Index>(f), col);
      EXPECT_NEAR(weights[f * obj.numPoses() + p], w[p], 1e-6) << "frame " << f << " pose " << p;
    }
    const Eigen::MatrixXd expected = obj.evaluate(w) * 0.01;
    double worst = 0.0;
    for (int v = 0; v < obj.numVertices(); ++v)
      for (int k = 0; k < 3; ++k) {
        double x = base[3 * v + k];
        for (int p = 0; p < obj.numPoses(); ++p) x += weights[f * obj.numPoses() + p] * deltas[p][3 * v + k];
        worst = std::max(worst, std::abs(x - expected(v, k)));
      }
    EXPECT_LT(worst, 1e-6 * (1 + obj.diagonal() * 0.01)) << "frame " << f;
  }
}

TEST_F(ExportTest, GuessesTheRigUnitAndSaysSo) {
  const std::string glb = dir.str("guess.glb");
  auto r = runCli("export --from '" + out + "' --rig '" + rig + "' --format glb --out '" + glb + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const core::Rig obj = core::loadRig(rig);
  EXPECT_NE(r.output.find(std::string("rig unit guessed as ") + core::rigUnitName(core::guessRigUnit(obj))),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(glb));
}

TEST_F(ExportTest, BadInputGetsAClearErrorAndWritesNothing) {
  const std::string target = dir.str("never.glb");
  auto fails = [&](const std::string& args, const std::string& needle) {
    auto r = runCli("export " + args + " --out '" + target + "'");
    EXPECT_NE(r.exitCode, 0) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << "expected '" << needle << "' in:\n" << r.output;
    EXPECT_FALSE(fs::exists(target));
  };
  fails("--from '" + dir.str("nowhere") + "' --rig '" + rig + "' --format glb", "no such folder");
  fails("--from '" + out + "' --rig '" + rig + "' --format fbx", "fbx");
  fails("--from '" + out + "' --rig '" + rig + "' --format glb --rig-unit km", "km");
  // A rig with another vertex count (but the same pose names, so only the count can be at fault).
  core::Rig grid = test::makeGridRig();
  const core::Rig tiny = core::loadRig(rig);
  grid.poseNames.resize(std::min(grid.numPoses(), tiny.numPoses()));
  grid.deltas.resize(grid.poseNames.size());
  for (size_t p = 0; p < grid.poseNames.size(); ++p) grid.poseNames[p] = tiny.poseNames[p];
  ASSERT_NE(grid.numVertices(), tiny.numVertices());
  const std::string other = dir.str("other-rig");
  core::saveRig(grid, other);
  fails("--from '" + out + "' --rig '" + other + "' --format glb", "vertices");
  fails("--from '" + out + "' --rig '" + other + "' --format mdd", "vertices");
  // A folder without mesh.pc2.
  const std::string partial = dir.str("partial");
  fs::create_directories(partial);
  fs::copy_file(out + "/curves.csv", partial + "/curves.csv");
  fs::copy_file(out + "/report.json", partial + "/report.json");
  fails("--from '" + partial + "' --rig '" + rig + "' --format mdd", "mesh.pc2");
}

// curves.csv holds the rig curves, and report.json says how well they reproduce mesh.pc2; for the global solve
// they are its weights (residual 0).
TEST_F(ExportTest, ReportStatesTheCurveFitResidual) {
  const core::Json local = core::Json::parseFile(out + "/report.json");
  const core::Json* m = local.find("metrics");
  ASSERT_TRUE(m && m->find("curve_fit_rms"));
  const double localRms = m->find("curve_fit_rms")->asNumber();
  EXPECT_GE(localRms, 0.0);
  EXPECT_LT(localRms, core::loadRig(rig).diagonal());
  const std::string g = dir.str("global");
  auto r = runCli("retarget --rig '" + rig + "' --take '" + take + "' --solver global --out '" + g + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const core::Json global = core::Json::parseFile(g + "/report.json");
  EXPECT_LT(global.find("metrics")->find("curve_fit_rms")->asNumber(), 1e-9);
}

}  // namespace
}  // namespace blendmap

namespace blendmap {
namespace {

// `retarget --export` writes the DCC files beside the results, each the same bytes `blendmap export` writes.
TEST(RetargetExport, WritesEveryFormatBesideTheResultsAsExportDoes) {
  test::TempDir dir("blendmap-retarget-export");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 20);
  const std::string out = dir.str("out");
  auto r = runCli("retarget --rig '" + rig + "' --take '" + take +
                  "' --fps 30 --rig-unit cm --export glb,anim,livelink,mdd --out '" + out + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* name : {"result.glb", "result.anim", "result_livelink.csv", "result.mdd"}) {
    EXPECT_NE(r.output.find(std::string("exported            ") + out + "/" + name), std::string::npos) << r.output;
    const std::string solo = dir.str(std::string("solo-") + name);
    const std::string format =
        std::string(name) == "result_livelink.csv" ? "livelink" : fs::path(name).extension().string().substr(1);
    auto e = runCli("export --from '" + out + "' --rig '" + rig + "' --format " + format + " --rig-unit cm --out '" +
                    solo + "' --quiet");
    ASSERT_EQ(e.exitCode, 0) << e.output;
    EXPECT_EQ(test::slurp(out + "/" + name), test::slurp(solo)) << name;
  }
  // An unknown format is a usage error before anything is solved or written.
  const std::string bad = dir.str("bad");
  r = runCli("retarget --rig '" + rig + "' --take '" + take + "' --export glb,fbx --out '" + bad + "'");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("unknown format 'fbx'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bad));
}

}  // namespace
}  // namespace blendmap
