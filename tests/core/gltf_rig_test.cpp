// glTF rigs (core/formats/gltf_rig.h) and the weld (core/formats/rig_weld.h), issue 12. Oracles: a glTF built here
// with tinygltf's own writer (two primitives, a sparse target, a node transform, a seam that must weld and a pair of
// lips that coincide at rest but part in a pose and must not), every expected number written out by hand; and the
// tiny OBJ rig exported by `blendmap export --format glb` and read back as a rig.

#include <tiny_gltf.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "core/formats/rig_io.h"
#include "core/formats/rig_weld.h"
#include "support/rig_compare.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {

// Appends `values` to buffer 0 as a view of their own (4-byte aligned) and an accessor over it.
template <class T>
int addAccessor(tinygltf::Model& m, const std::vector<T>& values, int componentType, int type, size_t count) {
  auto& b = m.buffers[0].data;
  while (b.size() % 4) b.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = b.size();
  v.byteLength = values.size() * sizeof(T);
  b.resize(b.size() + v.byteLength);
  std::memcpy(b.data() + v.byteOffset, values.data(), v.byteLength);
  m.bufferViews.push_back(v);
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
  a.componentType = componentType;
  a.type = type;
  a.count = count;
  if (type == TINYGLTF_TYPE_VEC3) {  // glTF requires min/max on POSITION
    a.minValues = {-1e3, -1e3, -1e3};
    a.maxValues = {1e3, 1e3, 1e3};
  }
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

int addFloats(tinygltf::Model& m, const std::vector<float>& values, int type, size_t count) {
  return addAccessor(m, values, TINYGLTF_COMPONENT_TYPE_FLOAT, type, count);
}

int addIndices(tinygltf::Model& m, const std::vector<uint16_t>& idx) {
  return addAccessor(m, idx, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, idx.size());
}

// Primitive A: a quad (vertices 0-3) as two triangles. Primitive B: a triangle (4-6) whose vertex 4 repeats A's
// vertex 1 in the neutral and both targets (a seam: must weld), and whose vertex 5 repeats A's vertex 2 in the
// neutral only (target "open" moves it: lips, must stay apart). Target "open" moves vertex 2 by (0, -1, 0) in A and
// leaves B's copy; target "smile" moves A's vertex 1 and B's vertex 4 by (0.5, 0, 0) and is sparse in B.
std::string writeTestGlb(const std::string& path) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.resize(1);
  const std::vector<float> posA = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<float> openA = {0, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0};
  const std::vector<float> smileA = {0, 0, 0, 0.5f, 0, 0, 0, 0, 0, 0, 0, 0};
  const std::vector<float> posB = {1, 0, 0, 1, 1, 0, 2, 0, 0};
  const std::vector<float> openB = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  tinygltf::Primitive a, b;
  a.mode = b.mode = TINYGLTF_MODE_TRIANGLES;
  a.attributes["POSITION"] = addFloats(m, posA, TINYGLTF_TYPE_VEC3, 4);
  a.indices = addIndices(m, {0, 1, 2, 0, 2, 3});
  a.targets.push_back({{"POSITION", addFloats(m, openA, TINYGLTF_TYPE_VEC3, 4)}});
  a.targets.push_back({{"POSITION", addFloats(m, smileA, TINYGLTF_TYPE_VEC3, 4)}});
  b.attributes["POSITION"] = addFloats(m, posB, TINYGLTF_TYPE_VEC3, 3);
  b.indices = addIndices(m, {0, 2, 1});
  b.targets.push_back({{"POSITION", addFloats(m, openB, TINYGLTF_TYPE_VEC3, 3)}});
  // Sparse: no base view (zeros), one substituted element: index 0 <- (0.5, 0, 0).
  {
    const int values = addFloats(m, {0.5f, 0, 0}, TINYGLTF_TYPE_VEC3, 1);
    const int indices = addIndices(m, {0});
    tinygltf::Accessor s;
    s.bufferView = -1;
    s.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    s.type = TINYGLTF_TYPE_VEC3;
    s.count = 3;
    s.minValues = {0, 0, 0};
    s.maxValues = {0.5, 0, 0};
    s.sparse.isSparse = true;
    s.sparse.count = 1;
    s.sparse.indices.bufferView = m.accessors[indices].bufferView;
    s.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    s.sparse.values.bufferView = m.accessors[values].bufferView;
    m.accessors.push_back(s);
    b.targets.push_back({{"POSITION", static_cast<int>(m.accessors.size()) - 1}});
  }
  tinygltf::Mesh mesh;
  mesh.name = "face";
  mesh.primitives = {a, b};
  tinygltf::Value::Array names = {tinygltf::Value(std::string("open")), tinygltf::Value(std::string("smile"))};
  tinygltf::Value::Object extras;
  extras["targetNames"] = tinygltf::Value(names);
  mesh.extras = tinygltf::Value(extras);
  m.meshes.push_back(mesh);
  tinygltf::Node root, child;
  child.mesh = 0;
  child.translation = {10, 0, 0};
  root.scale = {2, 2, 2};
  root.children = {1};
  m.nodes = {root, child};
  tinygltf::Scene scene;
  scene.nodes = {0};
  m.scenes = {scene};
  m.defaultScene = 0;
  tinygltf::TinyGLTF w;
  EXPECT_TRUE(w.WriteGltfSceneToFile(&m, path, true, true, false, true));
  return path;
}

TEST(GltfRig, PrimitivesMergeSparseTargetsReadTheNodeTransformAppliesAndSeamsWeldButLipsDoNot) {
  test::TempDir dir("blendmap-gltf-rig");
  const Rig rig = loadRig(writeTestGlb(dir.str("face.glb")));
  ASSERT_EQ(rig.poseNames, (std::vector<std::string>{"open", "smile"}));
  EXPECT_EQ(rig.weldedVertices, 1) << "B's vertex 4 is A's vertex 1; B's vertex 5 parts from A's 2 in 'open'";
  ASSERT_EQ(rig.numVertices(), 6);
  // World transform: scale 2 (root) after translate (10, 0, 0) (child): x' = 2 (x + 10).
  auto at = [&](int v) { return Eigen::RowVector3d(rig.neutral.row(v)); };
  EXPECT_TRUE(at(0).isApprox(Eigen::RowVector3d(20, 0, 0)));
  EXPECT_TRUE(at(1).isApprox(Eigen::RowVector3d(22, 0, 0)));
  EXPECT_TRUE(at(4).isApprox(Eigen::RowVector3d(22, 2, 0))) << "B's vertex 5, kept apart from A's vertex 2";
  EXPECT_TRUE(at(5).isApprox(Eigen::RowVector3d(24, 0, 0)));
  // Targets: the linear part only (no translation), 'open' moves A's vertex 2 by (0, -2, 0) after the scale.
  EXPECT_TRUE(Eigen::RowVector3d(rig.deltas[0].row(2)).isApprox(Eigen::RowVector3d(0, -2, 0)));
  EXPECT_EQ(rig.deltas[0].row(4).norm(), 0.0);
  EXPECT_TRUE(Eigen::RowVector3d(rig.deltas[1].row(1)).isApprox(Eigen::RowVector3d(1, 0, 0))) << "sparse, welded";
  // Faces: A's two triangles and B's, remapped onto the welded vertex 1.
  ASSERT_EQ(rig.numFaces(), 3);
  EXPECT_EQ(std::vector<int>(rig.faceIndices.begin() + 6, rig.faceIndices.end()), (std::vector<int>{1, 5, 4}));
}

TEST(GltfRig, TheWeldMergesOnlyVerticesThatCoincideInEveryPose) {
  Rig rig;
  rig.neutral.resize(4, 3);
  rig.neutral << 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0;
  rig.deltas = {Eigen::MatrixXd::Zero(4, 3), Eigen::MatrixXd::Zero(4, 3)};
  rig.poseNames = {"a", "b"};
  rig.faceOffsets = {0, 3, 6};
  rig.faceIndices = {0, 1, 3, 2, 3, 0};
  Rig apart = rig;
  apart.deltas[1](2, 1) = 0.1;  // vertices 1 and 2 part in pose b
  EXPECT_EQ(weldRig(apart).welded, 0);
  const WeldResult w = weldRig(rig);
  EXPECT_EQ(w.welded, 1);
  EXPECT_EQ(w.newIndex, (std::vector<int>{0, 1, 1, 2}));
  EXPECT_EQ(rig.faceIndices, (std::vector<int>{0, 1, 2, 1, 2, 0}));
}

TEST(GltfRig, OurGlbExportReadsBackAsTheRig) {
  test::TempDir dir("blendmap-gltf-back");
  const std::string objRig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 10);
  auto r = test::runCli("retarget --rig '" + objRig + "' --take '" + take + "' --out '" + dir.str("out") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = test::runCli("export --from '" + dir.str("out") + "' --rig '" + objRig + "' --format glb --rig-unit m --out '" +
                   dir.str("rig.glb") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Rig obj = loadRig(objRig);
  const Rig glb = loadRig(dir.str("rig.glb"));
  ASSERT_EQ(glb.poseNames, obj.poseNames);
  ASSERT_EQ(glb.numVertices(), obj.numVertices()) << "after the weld, the OBJ rig's vertices";
  // Same points (float32 in the file), whatever order the exporter chose: match each OBJ vertex to its nearest.
  const double worst = test::worstNearestVertexMismatch(obj, glb);
  EXPECT_LT(worst, 1e-5 * obj.diagonal());
  // And a take retargets on it as on the OBJ folder.
  r = test::runCli("retarget --rig '" + dir.str("rig.glb") + "' --take '" + take + "' --out '" + dir.str("out-glb") +
                   "' --quiet");
  EXPECT_EQ(r.exitCode, 0) << r.output;
}

TEST(GltfRig, BadFilesNameTheFileAndWhatIsWrong) {
  test::TempDir dir("blendmap-gltf-bad");
  const std::string junk = dir.write("junk.glb", "not a glb at all");
  EXPECT_NE(test::errorOf([&] { loadRig(junk); }).find("junk.glb: not a readable glTF 2.0 file"), std::string::npos);
  const std::string good = writeTestGlb(dir.str("face.glb"));
  const std::string bytes = test::slurp(good);
  const std::string cut = dir.write("cut.glb", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(test::errorOf([&] { loadRig(cut); }).find("cut.glb"), std::string::npos);
  // A scene without morph targets.
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.resize(1);
  tinygltf::Primitive p;
  p.attributes["POSITION"] = addFloats(m, {0, 0, 0, 1, 0, 0, 0, 1, 0}, TINYGLTF_TYPE_VEC3, 3);
  tinygltf::Mesh mesh;
  mesh.primitives = {p};
  m.meshes = {mesh};
  tinygltf::TinyGLTF w;
  ASSERT_TRUE(w.WriteGltfSceneToFile(&m, dir.str("plain.glb"), true, true, false, true));
  EXPECT_NE(test::errorOf([&] { loadRig(dir.str("plain.glb")); }).find("no mesh has morph targets"), std::string::npos);
}

}  // namespace
}  // namespace blendmap::core
