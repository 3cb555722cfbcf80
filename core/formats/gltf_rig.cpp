#include "core/formats/gltf_rig.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cstring>
#include <functional>

#include "core/formats/rig_weld.h"
#include "core/util/error.h"

namespace blendmap::core {

bool isGltfPath(const std::string& path) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  auto ends = [&](const char* s) {
    const size_t n = std::strlen(s);
    return lower.size() >= n && lower.compare(lower.size() - n, n, s) == 0;
  };
  return ends(".glb") || ends(".gltf");
}

namespace {

constexpr int kFloat = 5126;

// Bytes of one component of a glTF component type.
int componentBytes(int type) {
  switch (type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    case 5125:
    case 5126:
      return 4;
    default:
      return 0;
  }
}

// The element at `i` of a view (stride or tight packing) as unsigned integer (indices) or float.
const unsigned char* element(const tinygltf::Model& m, int viewIndex, size_t byteOffset, size_t i, size_t elementBytes,
                             const std::string& where) {
  if (viewIndex < 0 || viewIndex >= static_cast<int>(m.bufferViews.size()))
    throw Error(where + ": an accessor points at no buffer view");
  const tinygltf::BufferView& v = m.bufferViews[viewIndex];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) throw Error(where + ": a view has no buffer");
  const auto& data = m.buffers[v.buffer].data;
  const size_t stride = v.byteStride ? v.byteStride : elementBytes;
  const size_t at = v.byteOffset + byteOffset + i * stride;
  if (at + elementBytes > data.size() || at + elementBytes > v.byteOffset + v.byteLength)
    throw Error(where + ": an accessor reads past the end of its buffer (truncated file?)");
  return data.data() + at;
}

unsigned readIndex(const unsigned char* p, int type) {
  if (type == 5121) return *p;
  if (type == 5123) {
    uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// A VEC3 float accessor as #count by 3 doubles, sparse substitution included.
Eigen::MatrixXd readVec3(const tinygltf::Model& m, int index, const std::string& where) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) throw Error(where + ": no such accessor");
  const tinygltf::Accessor& a = m.accessors[index];
  if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != kFloat)
    throw Error(where + ": positions must be float VEC3 (found another type; re-export without quantisation)");
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(a.count), 3);
  if (a.bufferView >= 0)
    for (size_t i = 0; i < a.count; ++i) {
      float xyz[3];
      std::memcpy(xyz, element(m, a.bufferView, a.byteOffset, i, 12, where), 12);
      out.row(static_cast<Eigen::Index>(i)) << xyz[0], xyz[1], xyz[2];
    }
  if (a.sparse.isSparse) {
    const int it = a.sparse.indices.componentType;
    if (componentBytes(it) == 0 || it == kFloat) throw Error(where + ": sparse indices of an unknown type");
    for (int k = 0; k < a.sparse.count; ++k) {
      const unsigned idx = readIndex(
          element(m, a.sparse.indices.bufferView, a.sparse.indices.byteOffset, k, componentBytes(it), where), it);
      if (idx >= a.count) throw Error(where + ": a sparse index is past the accessor's count");
      float xyz[3];
      std::memcpy(xyz, element(m, a.sparse.values.bufferView, a.sparse.values.byteOffset, k, 12, where), 12);
      out.row(idx) << xyz[0], xyz[1], xyz[2];
    }
  }
  return out;
}

Eigen::Matrix4d nodeMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) M(r, c) = n.matrix[c * 4 + r];  // column-major
    return M;
  }
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3) T.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) T.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) T.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return T.matrix();
}

}  // namespace

Rig loadGltfRig(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  const bool binary = lower.size() >= 4 && lower.compare(lower.size() - 4, 4, ".glb") == 0;
  const bool ok =
      binary ? loader.LoadBinaryFromFile(&m, &err, &warn, path) : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  if (!ok) throw Error(path + ": not a readable glTF 2.0 file" + (err.empty() ? "" : " (" + err + ")"));
  int meshIndex = -1;
  for (size_t i = 0; i < m.meshes.size() && meshIndex < 0; ++i)
    for (const auto& p : m.meshes[i].primitives)
      if (!p.targets.empty()) meshIndex = static_cast<int>(i);
  if (meshIndex < 0)
    throw Error(path + ": no mesh has morph targets (export the face with its shape keys / blendshapes)");
  const tinygltf::Mesh& mesh = m.meshes[meshIndex];
  const std::string where = path + ": mesh '" + mesh.name + "'";

  Rig rig;
  rig.source = path;
  const size_t targets = mesh.primitives.front().targets.size();
  std::vector<Eigen::MatrixXd> neutralParts;
  std::vector<std::vector<Eigen::MatrixXd>> deltaParts(targets);
  int base = 0;
  for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    const tinygltf::Primitive& p = mesh.primitives[pi];
    const std::string pw = where + " primitive " + std::to_string(pi);
    if (p.mode != -1 && p.mode != TINYGLTF_MODE_TRIANGLES)
      throw Error(pw + ": only triangle primitives are read (mode " + std::to_string(p.mode) + ")");
    if (p.targets.size() != targets)
      throw Error(pw + ": has " + std::to_string(p.targets.size()) + " morph targets, the first primitive " +
                  std::to_string(targets));
    const auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) throw Error(pw + ": no POSITION attribute");
    const Eigen::MatrixXd P = readVec3(m, pos->second, pw);
    neutralParts.push_back(P);
    for (size_t t = 0; t < targets; ++t) {
      const auto tp = p.targets[t].find("POSITION");
      deltaParts[t].push_back(tp == p.targets[t].end() ? Eigen::MatrixXd::Zero(P.rows(), 3)
                                                       : readVec3(m, tp->second, pw + " target " + std::to_string(t)));
      if (deltaParts[t].back().rows() != P.rows())
        throw Error(pw + " target " + std::to_string(t) + ": its POSITION count differs from the primitive's");
    }
    const int nv = static_cast<int>(P.rows());
    if (p.indices >= 0) {
      const tinygltf::Accessor& ia = m.accessors.at(p.indices);
      const int bytes = componentBytes(ia.componentType);
      if (bytes == 0 || ia.componentType == kFloat) throw Error(pw + ": indices of an unknown type");
      if (ia.count % 3) throw Error(pw + ": the index count is not a multiple of three");
      for (size_t k = 0; k < ia.count; ++k) {
        const unsigned v = readIndex(element(m, ia.bufferView, ia.byteOffset, k, bytes, pw), ia.componentType);
        if (v >= static_cast<unsigned>(nv)) throw Error(pw + ": an index is past the vertex count");
        rig.faceIndices.push_back(base + static_cast<int>(v));
        if (k % 3 == 2) rig.faceOffsets.push_back(static_cast<int>(rig.faceIndices.size()));
      }
    } else {
      for (int v = 0; v + 2 < nv; v += 3) {
        for (int c = 0; c < 3; ++c) rig.faceIndices.push_back(base + v + c);
        rig.faceOffsets.push_back(static_cast<int>(rig.faceIndices.size()));
      }
    }
    base += nv;
  }
  auto stack = [](const std::vector<Eigen::MatrixXd>& parts) {
    Eigen::Index rows = 0;
    for (const auto& p : parts) rows += p.rows();
    Eigen::MatrixXd out(rows, 3);
    Eigen::Index at = 0;
    for (const auto& p : parts) out.middleRows(at, p.rows()) = p, at += p.rows();
    return out;
  };
  rig.neutral = stack(neutralParts);
  for (size_t t = 0; t < targets; ++t) rig.deltas.push_back(stack(deltaParts[t]));

  // Names: extras.targetNames, then the accessor names, then target<i>.
  std::vector<std::string> names(targets);
  if (mesh.extras.Has("targetNames") && mesh.extras.Get("targetNames").IsArray()) {
    const tinygltf::Value& tn = mesh.extras.Get("targetNames");
    for (size_t t = 0; t < targets && t < tn.ArrayLen(); ++t)
      if (tn.Get(static_cast<int>(t)).IsString()) names[t] = tn.Get(static_cast<int>(t)).Get<std::string>();
  }
  for (size_t t = 0; t < targets; ++t) {
    if (names[t].empty()) {
      const auto tp = mesh.primitives.front().targets[t].find("POSITION");
      if (tp != mesh.primitives.front().targets[t].end()) names[t] = m.accessors[tp->second].name;
    }
    if (names[t].empty()) names[t] = "target" + std::to_string(t);
  }
  for (size_t t = 0; t < targets; ++t)
    for (size_t u = 0; u < t; ++u)
      if (names[t] == names[u]) throw Error(where + ": two morph targets are both named '" + names[t] + "'");
  rig.poseNames = names;

  // The first node instancing the mesh: its world transform (parents included).
  std::vector<int> parent(m.nodes.size(), -1);
  for (size_t n = 0; n < m.nodes.size(); ++n)
    for (int c : m.nodes[n].children)
      if (c >= 0 && c < static_cast<int>(m.nodes.size())) parent[c] = static_cast<int>(n);
  for (size_t n = 0; n < m.nodes.size(); ++n) {
    if (m.nodes[n].mesh != meshIndex) continue;
    Eigen::Matrix4d W = Eigen::Matrix4d::Identity();
    int guard = 0;
    for (int k = static_cast<int>(n); k >= 0 && guard++ < 1000; k = parent[k]) W = nodeMatrix(m.nodes[k]) * W;
    const Eigen::Matrix3d L = W.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = W.topRightCorner<3, 1>();
    rig.neutral = ((rig.neutral * L.transpose()).rowwise() + t.transpose()).eval();
    for (Eigen::MatrixXd& d : rig.deltas) d = (d * L.transpose()).eval();
    break;
  }
  if (rig.numPoses() < 2)
    throw Error(where + ": a rig needs at least two morph targets (found " + std::to_string(rig.numPoses()) + ")");
  rig.weldedVertices = weldRig(rig).welded;
  rig.validate(path);
  return rig;
}

}  // namespace blendmap::core
