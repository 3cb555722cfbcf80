#include "core/mesh/mesh_topology.h"

#include <algorithm>
#include <numeric>
#include <queue>

#include "core/mesh/polygon_mesh.h"

namespace blendmap::core {

MeshTopology buildMeshTopology(const PolygonMesh& mesh, const Eigen::MatrixXd& vertices) {
  const int nv = mesh.numVertices();
  const std::vector<std::pair<int, int>> edges = mesh.edges();
  MeshTopology t;
  t.offsets.assign(nv + 1, 0);
  for (const auto& [u, v] : edges) ++t.offsets[u + 1], ++t.offsets[v + 1];
  for (int v = 0; v < nv; ++v) t.offsets[v + 1] += t.offsets[v];
  // Edges come sorted by (u, v), u < v: every vertex receives its smaller neighbours (as the v of an edge) before
  // its larger ones (as the u), each kind ascending, so every row is sorted without sorting it.
  std::vector<int> fill(t.offsets.begin(), t.offsets.end() - 1);
  t.neighbours.resize(t.offsets[nv]);
  for (const auto& [u, v] : edges) t.neighbours[fill[u]++] = v, t.neighbours[fill[v]++] = u;
  t.lengths.resize(t.neighbours.size());
  for (int v = 0; v < nv; ++v)
    for (int k = t.offsets[v]; k < t.offsets[v + 1]; ++k)
      t.lengths[k] = (vertices.row(t.neighbours[k]) - vertices.row(v)).norm();
  return t;
}

MeshTopology buildMeshTopology(const Eigen::MatrixXd& vertices, const std::vector<int>& faceOffsets,
                               const std::vector<int>& faceIndices) {
  return buildMeshTopology(PolygonMesh(vertices, faceOffsets, faceIndices), vertices);
}

std::vector<std::pair<int, int>> MeshTopology::edges() const {
  std::vector<std::pair<int, int>> out;
  for (int v = 0; v < numVertices(); ++v)
    for (int k = offsets[v]; k < offsets[v + 1]; ++k)
      if (v < neighbours[k]) out.emplace_back(v, neighbours[k]);
  return out;
}

std::vector<int> MeshTopology::components(int* count) const {
  const int nv = numVertices();
  std::vector<int> comp(nv, -1);
  std::vector<int> sizes;
  std::vector<int> stack;
  for (int s = 0; s < nv; ++s) {
    if (comp[s] >= 0) continue;
    int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    stack.push_back(s);
    comp[s] = id;
    while (!stack.empty()) {
      int v = stack.back();
      stack.pop_back();
      ++sizes[id];
      for (int k = offsets[v]; k < offsets[v + 1]; ++k)
        if (comp[neighbours[k]] < 0) {
          comp[neighbours[k]] = id;
          stack.push_back(neighbours[k]);
        }
    }
  }
  // Renumber by size, largest first, so "component 0" means the main surface.
  std::vector<int> order(sizes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return sizes[a] > sizes[b]; });
  std::vector<int> rank(sizes.size());
  for (size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
  for (int& c : comp) c = rank[c];
  if (count) *count = static_cast<int>(sizes.size());
  return comp;
}

void geodesicVoronoi(const MeshTopology& topo, const std::vector<int>& sources, std::vector<double>& distance,
                     std::vector<int>& owner, double maxDistance) {
  const int nv = topo.numVertices();
  distance.assign(nv, std::numeric_limits<double>::infinity());
  owner.assign(nv, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (size_t s = 0; s < sources.size(); ++s) {
    int v = sources[s];
    if (distance[v] > 0.0 || owner[v] < 0) {
      distance[v] = 0.0;
      if (owner[v] < 0) owner[v] = static_cast<int>(s);
      queue.emplace(0.0, v);
    }
  }
  while (!queue.empty()) {
    auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (int k = topo.offsets[v]; k < topo.offsets[v + 1]; ++k) {
      int u = topo.neighbours[k];
      double nd = d + topo.lengths[k];
      if (nd < distance[u] && nd <= maxDistance) {
        distance[u] = nd;
        owner[u] = owner[v];
        queue.emplace(nd, u);
      }
    }
  }
}

}  // namespace blendmap::core
