#include "core/mesh/polygon_mesh.h"

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <mutex>

#include "core/util/error.h"

namespace blendmap::core {

namespace {

struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;

uint64_t edgeKey(int u, int v) {
  if (u > v) std::swap(u, v);
  return (static_cast<uint64_t>(u) << 32) | static_cast<uint32_t>(v);
}
std::pair<int, int> edgeOf(uint64_t key) {
  return {static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu)};
}

}  // namespace

struct PolygonMesh::Impl {
  OmMesh mesh;
  int numVertices = 0, numFaces = 0;
  std::vector<int> original;     ///< per OpenMesh vertex: the input vertex (itself, or the one it copies)
  std::vector<int> copyOffsets;  ///< #V+1 into copies (CSR); empty when no face was refused
  std::vector<int> copies;       ///< OpenMesh vertices that copy input vertex v: copies[copyOffsets[v] ..)
  std::vector<std::pair<int, int>> looseEdges;  ///< edges of degenerate faces (u < v)
  std::vector<int> refused, degenerate;

  /// Edges as sorted unique keys in input numbering, with the number of polygon sides on each (two per edge of a
  /// degenerate face, which runs along it and back).
  std::vector<std::pair<uint64_t, int>> edgeFaces() const {
    std::vector<std::pair<uint64_t, int>> keyed;
    keyed.reserve(mesh.n_edges() + looseEdges.size());
    for (auto e : mesh.edges()) {
      const int u = original[e.v0().idx()], v = original[e.v1().idx()];
      if (u == v) continue;
      keyed.emplace_back(edgeKey(u, v), int(!e.h0().is_boundary()) + int(!e.h1().is_boundary()));
    }
    for (const auto& [u, v] : looseEdges) keyed.emplace_back(edgeKey(u, v), 2);  // a two-corner face: both sides
    std::sort(keyed.begin(), keyed.end());
    std::vector<std::pair<uint64_t, int>> out;
    for (const auto& [key, faces] : keyed)
      if (!out.empty() && out.back().first == key)
        out.back().second += faces;
      else
        out.emplace_back(key, faces);
    return out;
  }
};

PolygonMesh::PolygonMesh(const Eigen::MatrixXd& vertices, const std::vector<int>& faceOffsets,
                         const std::vector<int>& faceIndices)
    : impl_(std::make_unique<Impl>()) {
  // OpenMesh prints "complex edge" to its error stream for every refused face; we count and report them instead.
  static std::once_flag quiet;
  std::call_once(quiet, [] { ::omerr().disable(); });

  Impl& m = *impl_;
  const int nv = static_cast<int>(vertices.rows());
  const int nf = faceOffsets.empty() ? 0 : static_cast<int>(faceOffsets.size()) - 1;
  if (!faceOffsets.empty() && (faceOffsets.front() != 0 || faceOffsets.back() != static_cast<int>(faceIndices.size())))
    throw Error("polygon mesh: face offsets must run from 0 to the number of face indices (" +
                std::to_string(faceIndices.size()) + ")");
  m.numVertices = nv;
  m.numFaces = nf;
  m.mesh.reserve(nv, faceIndices.size() / 2 + nv, nf);
  m.original.resize(nv);
  for (int v = 0; v < nv; ++v) {
    m.mesh.add_vertex(OmMesh::Point(vertices(v, 0), vertices(v, 1), vertices(v, 2)));
    m.original[v] = v;
  }
  std::vector<std::pair<int, int>> copyOf;  // (input vertex, OpenMesh copy)
  std::vector<int> corners;
  std::vector<OpenMesh::VertexHandle> handles;
  for (int f = 0; f < nf; ++f) {
    const int b = faceOffsets[f], e = faceOffsets[f + 1];
    if (e < b) throw Error("polygon mesh: face " + std::to_string(f) + " has a negative number of corners");
    corners.clear();
    for (int k = b; k < e; ++k) {
      const int v = faceIndices[k];
      if (v < 0 || v >= nv)
        throw Error("polygon mesh: face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                    " but the mesh has " + std::to_string(nv) + " vertices");
      if (corners.empty() || corners.back() != v) corners.push_back(v);
    }
    while (corners.size() > 1 && corners.front() == corners.back()) corners.pop_back();
    if (corners.size() < 3) {
      m.degenerate.push_back(f);
      if (corners.size() == 2)
        m.looseEdges.emplace_back(std::min(corners[0], corners[1]), std::max(corners[0], corners[1]));
      continue;
    }
    std::vector<int> sorted = corners;
    std::sort(sorted.begin(), sorted.end());
    const bool repeats = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
    handles.clear();
    for (int v : corners) handles.emplace_back(v);
    // OpenMesh cannot hold a corner twice in one face; it refuses the other non-manifold cases itself.
    if (!repeats && m.mesh.add_face(handles).is_valid()) continue;
    m.refused.push_back(f);
    handles.clear();
    for (int v : corners) {
      // By value: add_vertex may grow the point array, and a reference into it would then dangle (found by
      // fuzz_obj under AddressSanitizer: a heap use after free).
      const OmMesh::Point point = m.mesh.point(OpenMesh::VertexHandle(v));
      const OpenMesh::VertexHandle copy = m.mesh.add_vertex(point);
      m.original.push_back(v);
      copyOf.emplace_back(v, copy.idx());
      handles.push_back(copy);
    }
    m.mesh.add_face(handles);  // fresh corners: always accepted
  }
  if (!copyOf.empty()) {
    std::sort(copyOf.begin(), copyOf.end());
    m.copyOffsets.assign(nv + 1, 0);
    for (const auto& [v, c] : copyOf) ++m.copyOffsets[v + 1];
    for (int v = 0; v < nv; ++v) m.copyOffsets[v + 1] += m.copyOffsets[v];
    for (const auto& [v, c] : copyOf) m.copies.push_back(c);
  }
  std::sort(m.looseEdges.begin(), m.looseEdges.end());
  m.looseEdges.erase(std::unique(m.looseEdges.begin(), m.looseEdges.end()), m.looseEdges.end());
}

PolygonMesh::~PolygonMesh() = default;
PolygonMesh::PolygonMesh(PolygonMesh&&) noexcept = default;
PolygonMesh& PolygonMesh::operator=(PolygonMesh&&) noexcept = default;

int PolygonMesh::numVertices() const {
  return impl_->numVertices;
}
int PolygonMesh::numFaces() const {
  return impl_->numFaces;
}
const std::vector<int>& PolygonMesh::refusedFaces() const {
  return impl_->refused;
}
const std::vector<int>& PolygonMesh::degenerateFaces() const {
  return impl_->degenerate;
}

MeshDefects PolygonMesh::defects() const {
  MeshDefects d;
  d.refusedFaces = static_cast<int>(impl_->refused.size());
  d.degenerateFaces = static_cast<int>(impl_->degenerate.size());
  return d;
}

std::vector<int> PolygonMesh::oneRing(int v) const {
  const Impl& m = *impl_;
  std::vector<int> out;
  auto circulate = [&](int h) {
    for (auto w : m.mesh.vv_range(OpenMesh::VertexHandle(h))) out.push_back(m.original[w.idx()]);
  };
  circulate(v);
  if (!m.copyOffsets.empty())
    for (int k = m.copyOffsets[v]; k < m.copyOffsets[v + 1]; ++k) circulate(m.copies[k]);
  for (const auto& [a, b] : m.looseEdges) {
    if (a == v) out.push_back(b);
    if (b == v) out.push_back(a);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  out.erase(std::remove(out.begin(), out.end(), v), out.end());
  return out;
}

std::vector<std::pair<int, int>> PolygonMesh::edges() const {
  std::vector<std::pair<int, int>> out;
  for (const auto& [key, faces] : impl_->edgeFaces()) out.push_back(edgeOf(key));
  return out;
}

std::vector<std::pair<int, int>> PolygonMesh::boundaryEdges() const {
  std::vector<std::pair<int, int>> out;
  for (const auto& [key, faces] : impl_->edgeFaces())
    if (faces == 1) out.push_back(edgeOf(key));
  return out;
}

std::vector<char> PolygonMesh::boundaryVertices() const {
  std::vector<char> out(impl_->numVertices, 0);
  for (const auto& [u, v] : boundaryEdges()) out[u] = out[v] = 1;
  return out;
}

}  // namespace blendmap::core
