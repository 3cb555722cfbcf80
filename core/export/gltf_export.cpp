#include "core/export/gltf_export.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <sstream>

#include "core/mesh/mesh_geometry.h"
#include "core/mesh/triangulation.h"
#include "core/util/error.h"

namespace blendmap::core {

namespace {

constexpr int kArrayBuffer = 34962;         // bufferView target of vertex attributes
constexpr int kElementArrayBuffer = 34963;  // bufferView target of indices

// Appends a tightly packed block to buffer 0 as its own buffer view (4-byte aligned, as glTF requires of floats)
// and returns the view's index.
int addView(tinygltf::Model& m, const void* data, size_t bytes, int target) {
  std::vector<unsigned char>& b = m.buffers[0].data;
  while (b.size() % 4) b.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = b.size();
  v.byteLength = bytes;
  v.target = target;
  b.resize(b.size() + bytes);
  std::memcpy(b.data() + v.byteOffset, data, bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int addAccessor(tinygltf::Model& m, int view, int componentType, size_t count, int type, std::vector<double> min = {},
                std::vector<double> max = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.byteOffset = 0;
  a.componentType = componentType;
  a.count = count;
  a.type = type;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

// A VEC3 float attribute with the min/max glTF requires of POSITION accessors (morph targets included).
int addVec3(tinygltf::Model& m, const Eigen::MatrixXd& points, double scale, bool bounds) {
  std::vector<float> f(static_cast<size_t>(points.rows()) * 3);
  std::vector<double> lo(3, 0.0), hi(3, 0.0);
  for (Eigen::Index v = 0; v < points.rows(); ++v)
    for (int k = 0; k < 3; ++k) {
      const float x = static_cast<float>(points(v, k) * scale);
      f[3 * v + k] = x;
      if (v == 0 || x < lo[k]) lo[k] = x;
      if (v == 0 || x > hi[k]) hi[k] = x;
    }
  const int view = addView(m, f.data(), f.size() * sizeof(float), kArrayBuffer);
  if (!bounds) lo.clear(), hi.clear();
  return addAccessor(m, view, TINYGLTF_COMPONENT_TYPE_FLOAT, static_cast<size_t>(points.rows()), TINYGLTF_TYPE_VEC3, lo,
                     hi);
}

// A morph target's POSITION as a sparse accessor: #V entries, zero but at the shape's vertices (ascending, as glTF
// requires of sparse indices). min/max cover the implicit zeros too.
int addSparseVec3(tinygltf::Model& m, int numVertices, const SplitShape& shape, double scale) {
  std::vector<uint32_t> indices(shape.vertices.begin(), shape.vertices.end());
  std::vector<float> values(indices.size() * 3);
  std::vector<double> lo(3, 0.0), hi(3, 0.0);
  for (size_t j = 0; j < indices.size(); ++j)
    for (int k = 0; k < 3; ++k) {
      const float x = static_cast<float>(shape.deltas(static_cast<Eigen::Index>(j), k) * scale);
      values[3 * j + k] = x;
      lo[k] = std::min<double>(lo[k], x);
      hi[k] = std::max<double>(hi[k], x);
    }
  tinygltf::Accessor a;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.count = static_cast<size_t>(numVertices);
  a.type = TINYGLTF_TYPE_VEC3;
  a.minValues = lo;
  a.maxValues = hi;
  a.sparse.isSparse = true;
  a.sparse.count = static_cast<int>(indices.size());
  a.sparse.indices.bufferView = addView(m, indices.data(), indices.size() * sizeof(uint32_t), 0);
  a.sparse.indices.byteOffset = 0;
  a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.sparse.values.bufferView = addView(m, values.data(), values.size() * sizeof(float), 0);
  a.sparse.values.byteOffset = 0;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

// One morph target: a dense rig pose or a sparse split shape.
struct Target {
  std::string name;
  const Eigen::MatrixXd* dense = nullptr;
  const SplitShape* sparse = nullptr;
};

std::string writeGlb(const Rig& rig, const std::vector<Target>& targets, const Eigen::MatrixXd& curves,
                     const std::vector<double>& times, const GltfExportOptions& options, tinygltf::Value assetExtras);

}  // namespace

std::string gltfBinary(const Rig& rig, const Eigen::MatrixXd& curves, const std::vector<double>& times,
                       const GltfExportOptions& options) {
  std::vector<Target> targets(rig.numPoses());
  for (int p = 0; p < rig.numPoses(); ++p) targets[p] = {rig.poseNames[p], &rig.deltas[p], nullptr};
  return writeGlb(rig, targets, curves, times, options, {});
}

std::string gltfBinary(const Rig& rig, const SplitShapes& split, const std::vector<double>& times,
                       const GltfExportOptions& options) {
  std::vector<Target> targets(split.shapes.size());
  for (size_t k = 0; k < split.shapes.size(); ++k) targets[k] = {split.shapes[k].name, nullptr, &split.shapes[k]};
  // What the split is and how far it is from the blended mesh, for whoever opens the file later.
  tinygltf::Value::Object info;
  info["split"] = tinygltf::Value(split.kind);
  info["residual_rms"] = tinygltf::Value(split.residualRms);
  info["residual_max"] = tinygltf::Value(split.residualMax);
  info["rig_unit_metres"] = tinygltf::Value(options.metresPerUnit);
  tinygltf::Value::Object extras;
  extras["blendmap"] = tinygltf::Value(std::move(info));
  return writeGlb(rig, targets, split.curves, times, options, tinygltf::Value(std::move(extras)));
}

namespace {

std::string writeGlb(const Rig& rig, const std::vector<Target>& targets, const Eigen::MatrixXd& curves,
                     const std::vector<double>& times, const GltfExportOptions& options, tinygltf::Value assetExtras) {
  const int np = static_cast<int>(targets.size());
  if (curves.cols() != np)
    throw Error("internal: " + std::to_string(curves.cols()) + " curves for " + std::to_string(np) + " morph targets");
  if (np == 0) throw Error("glTF export: no morph targets to write (the take uses no pose?)");
  if (static_cast<size_t>(curves.rows()) != times.size() || times.empty())
    throw Error("internal: glTF export needs one time per frame and at least one frame");
  for (size_t f = 1; f < times.size(); ++f)
    if (!(times[f] > times[f - 1]))
      throw Error("glTF export: the frame times must increase (frame " + std::to_string(f) + ")");
  const Triangulation tri = triangulatePolygons(rig.neutral, rig.faceOffsets, rig.faceIndices);
  if (tri.numTriangles() == 0) throw Error(rig.source + ": the rig has no faces to export as a glTF mesh");

  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "blendmap";
  m.asset.extras = std::move(assetExtras);
  m.buffers.resize(1);
  const double s = options.metresPerUnit;

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = addVec3(m, rig.neutral, s, true);
  prim.attributes["NORMAL"] = addVec3(m, vertexNormals(rig.neutral, tri.indices), 1.0, false);
  uint32_t maxIndex = 0;
  for (uint32_t i : tri.indices) maxIndex = std::max(maxIndex, i);
  const int indexView = addView(m, tri.indices.data(), tri.indices.size() * sizeof(uint32_t), kElementArrayBuffer);
  prim.indices = addAccessor(m, indexView, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, tri.indices.size(),
                             TINYGLTF_TYPE_SCALAR, {0.0}, {static_cast<double>(maxIndex)});
  tinygltf::Value::Array names;
  for (const Target& t : targets) {
    const int accessor = t.dense ? addVec3(m, *t.dense, s, true) : addSparseVec3(m, rig.numVertices(), *t.sparse, s);
    prim.targets.push_back({{"POSITION", accessor}});
    names.emplace_back(t.name);
  }
  tinygltf::Mesh mesh;
  mesh.name = options.name;
  mesh.primitives.push_back(prim);
  mesh.weights.assign(np, 0.0);
  tinygltf::Value::Object extras;
  extras["targetNames"] = tinygltf::Value(std::move(names));
  mesh.extras = tinygltf::Value(std::move(extras));
  m.meshes.push_back(mesh);

  // Node 0 is the root (Unreal imports a mesh under a root as a skeletal mesh); node 1 carries the mesh.
  tinygltf::Node root, face;
  root.name = "root";
  root.children = {1};
  face.name = options.name;
  face.mesh = 0;
  m.nodes = {root, face};
  tinygltf::Scene scene;
  scene.name = options.name;
  scene.nodes = {0};
  m.scenes.push_back(scene);
  m.defaultScene = 0;

  // The animation: input = times (seconds), output = frames x P weights, frame-major as glTF's weights path wants.
  std::vector<float> t(times.begin(), times.end());
  const int timeView = addView(m, t.data(), t.size() * sizeof(float), 0);
  const int input = addAccessor(m, timeView, TINYGLTF_COMPONENT_TYPE_FLOAT, t.size(), TINYGLTF_TYPE_SCALAR,
                                {static_cast<double>(t.front())}, {static_cast<double>(t.back())});
  std::vector<float> w(static_cast<size_t>(curves.rows()) * np);
  for (Eigen::Index f = 0; f < curves.rows(); ++f)
    for (int p = 0; p < np; ++p) w[static_cast<size_t>(f) * np + p] = static_cast<float>(curves(f, p));
  const int weightView = addView(m, w.data(), w.size() * sizeof(float), 0);
  const int output = addAccessor(m, weightView, TINYGLTF_COMPONENT_TYPE_FLOAT, w.size(), TINYGLTF_TYPE_SCALAR);
  tinygltf::Animation anim;
  anim.name = options.name;
  tinygltf::AnimationSampler sampler;
  sampler.input = input;
  sampler.output = output;
  sampler.interpolation = "LINEAR";
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = 1;
  channel.target_path = "weights";
  anim.channels.push_back(channel);
  m.animations.push_back(anim);

  while (m.buffers[0].data.size() % 4) m.buffers[0].data.push_back(0);
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&m, out, false, true)) throw Error("glTF export: tinygltf could not write");
  return out.str();
}

}  // namespace

}  // namespace blendmap::core
