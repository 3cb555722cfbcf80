#include "core/model/feature_graph.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "core/util/error.h"

namespace blendmap::core {

std::vector<int> FeatureGraph::patch(int i) const {
  std::vector<int> p = {i};
  p.insert(p.end(), neighbours[i].begin(), neighbours[i].end());
  return p;
}

FeatureGraph graphFromEdges(int numFeatures, std::vector<std::pair<int, int>> edges) {
  for (auto& e : edges)
    if (e.first > e.second) std::swap(e.first, e.second);
  edges.erase(std::remove_if(edges.begin(), edges.end(), [](const auto& e) { return e.first == e.second; }),
              edges.end());
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  FeatureGraph g;
  g.edges = std::move(edges);
  g.neighbours.assign(numFeatures, {});
  for (const auto& [i, j] : g.edges) {
    g.neighbours[i].push_back(j);
    g.neighbours[j].push_back(i);
  }
  for (auto& n : g.neighbours) std::sort(n.begin(), n.end());
  return g;
}

namespace {
// The `count` nearest other features of i on the neutral, by Euclidean distance.
std::vector<int> nearestFeatures(const Rig& rig, const std::vector<int>& fv, int i, int count) {
  std::vector<std::pair<double, int>> d;
  for (int j = 0; j < static_cast<int>(fv.size()); ++j)
    if (j != i) d.emplace_back((rig.neutral.row(fv[i]) - rig.neutral.row(fv[j])).squaredNorm(), j);
  count = std::min<int>(count, static_cast<int>(d.size()));
  std::partial_sort(d.begin(), d.begin() + count, d.end());
  std::vector<int> out;
  for (int k = 0; k < count; ++k) out.push_back(d[k].second);
  return out;
}
}  // namespace

FeatureGraph buildFeatureGraph(const Rig& rig, const MeshTopology& topology, const std::vector<int>& featureVertices,
                               const FeatureGraphOptions& options) {
  const int nf = static_cast<int>(featureVertices.size());
  std::vector<std::pair<int, int>> edges;
  if (options.kind == GraphKind::MeshEdges) {
    std::unordered_map<int, int> featureOf;
    for (int i = 0; i < nf; ++i) featureOf.emplace(featureVertices[i], i);
    for (int i = 0; i < nf; ++i) {
      int v = featureVertices[i];
      for (int k = topology.offsets[v]; k < topology.offsets[v + 1]; ++k) {
        auto it = featureOf.find(topology.neighbours[k]);
        if (it != featureOf.end()) edges.emplace_back(i, it->second);
      }
    }
  } else if (options.kind == GraphKind::KNearest) {
    for (int i = 0; i < nf; ++i)
      for (int j : nearestFeatures(rig, featureVertices, i, options.k)) edges.emplace_back(i, j);
  } else {
    std::vector<double> dist;
    std::vector<int> owner;
    geodesicVoronoi(topology, featureVertices, dist, owner);
    for (int v = 0; v < topology.numVertices(); ++v) {
      if (owner[v] < 0) continue;
      for (int k = topology.offsets[v]; k < topology.offsets[v + 1]; ++k) {
        int o = owner[topology.neighbours[k]];
        if (o >= 0 && o != owner[v]) edges.emplace_back(owner[v], o);
      }
    }
    // Several markers on one vertex share a cell; link them to each other.
    std::unordered_map<int, int> first;
    for (int i = 0; i < nf; ++i) {
      auto [it, inserted] = first.emplace(featureVertices[i], i);
      if (!inserted) edges.emplace_back(it->second, i);
    }
  }
  FeatureGraph g = graphFromEdges(nf, edges);
  if (options.kind != GraphKind::MeshEdges) {
    const int want = std::min(options.minNeighbours, nf - 1);
    bool added = false;
    for (int i = 0; i < nf; ++i)
      if (static_cast<int>(g.neighbours[i].size()) < want) {
        for (int j : nearestFeatures(rig, featureVertices, i, want)) edges.emplace_back(i, j);
        added = true;
      }
    if (added) g = graphFromEdges(nf, edges);
  }
  return g;
}

}  // namespace blendmap::core
