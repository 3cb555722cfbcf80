#include "core/blend/blender.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

namespace blendmap::core {

namespace {
// Truncated Dijkstra from one source: (vertex, distance) pairs within maxDistance.
void truncatedDijkstra(const MeshTopology& topo, int source, double maxDistance, std::vector<double>& dist,
                       std::vector<int>& touched, std::vector<std::pair<int, double>>& out) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[source] = 0.0;
  touched.push_back(source);
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    out.emplace_back(v, d);
    for (int k = topo.offsets[v]; k < topo.offsets[v + 1]; ++k) {
      int u = topo.neighbours[k];
      double nd = d + topo.lengths[k];
      if (nd <= maxDistance && nd < dist[u]) {
        if (dist[u] == std::numeric_limits<double>::infinity()) touched.push_back(u);
        dist[u] = nd;
        queue.emplace(nd, u);
      }
    }
  }
  for (int v : touched) dist[v] = std::numeric_limits<double>::infinity();
  touched.clear();
}
}  // namespace

Blender::Blender(const Rig& rig, const MeshTopology& topology, const std::vector<int>& fv, const BlendOptions& options)
    : rig_(rig) {
  const int nv = rig.numVertices();
  const int nf = static_cast<int>(fv.size());
  const int K = std::max(1, options.maxFeatures);

  // sigma from the median nearest-feature spacing.
  std::vector<double> nearest(nf, std::numeric_limits<double>::infinity());
  if (nf > 1 && nf <= 4000) {
    for (int i = 0; i < nf; ++i)
      for (int j = 0; j < nf; ++j)
        if (i != j && fv[i] != fv[j])
          nearest[i] = std::min(nearest[i], (rig.neutral.row(fv[i]) - rig.neutral.row(fv[j])).norm());
  } else if (nf > 1) {
    // Dense: the mesh edges around each feature vertex give the spacing.
    for (int i = 0; i < nf; ++i)
      for (int k = topology.offsets[fv[i]]; k < topology.offsets[fv[i] + 1]; ++k)
        nearest[i] = std::min(nearest[i], topology.lengths[k]);
  }
  std::vector<double> finite;
  for (double d : nearest)
    if (std::isfinite(d)) finite.push_back(d);
  double spacing = rig.diagonal() * 0.05;
  if (!finite.empty()) {
    std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
    spacing = finite[finite.size() / 2];
  }
  sigma_ = std::max(1e-12, options.radius * spacing);
  const double cutoff = 3.0 * sigma_;

  // Candidate (feature, distance) lists per vertex.
  std::vector<std::vector<std::pair<double, int>>> cand(nv);
  if (options.geodesic) {
    std::vector<double> dist(nv, std::numeric_limits<double>::infinity());
    std::vector<int> touched;
    std::vector<std::pair<int, double>> reached;
    for (int i = 0; i < nf; ++i) {
      reached.clear();
      truncatedDijkstra(topology, fv[i], cutoff, dist, touched, reached);
      for (auto [v, d] : reached) cand[v].emplace_back(d, i);
    }
  }
  std::unordered_map<int, int> ownerOf;
  if (options.ownVertex)
    for (int i = 0; i < nf; ++i) ownerOf.emplace(fv[i], i);

  offsets_.assign(nv + 1, 0);
  for (int v = 0; v < nv; ++v) {
    auto& c = cand[v];
    if (options.ownVertex) {
      auto it = ownerOf.find(v);
      if (it != ownerOf.end()) c.assign(1, {0.0, it->second});
    }
    if (c.empty() && nf > 0) {
      // Not reachable along the surface within the cut-off: nearest features in space.
      for (int i = 0; i < nf; ++i) c.emplace_back((rig.neutral.row(v) - rig.neutral.row(fv[i])).norm(), i);
    }
    const int keep = std::min<int>(K, static_cast<int>(c.size()));
    std::partial_sort(c.begin(), c.begin() + keep, c.end());
    c.resize(keep);
    double dmin = keep ? c[0].first : 0.0;
    double total = 0.0;
    std::vector<double> w(keep);
    for (int k = 0; k < keep; ++k) {
      // Shifting by the nearest distance keeps far vertices from underflowing to 0/0.
      double d = c[k].first, d0 = dmin;
      w[k] = std::exp(-(d * d - d0 * d0) / (2.0 * sigma_ * sigma_));
      total += w[k];
    }
    for (int k = 0; k < keep; ++k) {
      features_.push_back(c[k].second);
      phi_.push_back(static_cast<float>(w[k] / total));
    }
    offsets_[v + 1] = static_cast<int>(features_.size());
    std::vector<std::pair<double, int>>().swap(c);
  }

  meanPhi_.assign(nf, 0.0);
  const std::vector<int> moving = rig.movingVertices();
  for (int v : moving) forEachWeight(v, [&](int i, float p) { meanPhi_[i] += p; });
  if (!moving.empty())
    for (double& m : meanPhi_) m /= static_cast<double>(moving.size());
}

void Blender::blend(const LabelSet& labels, const FeatureWeights& w, Eigen::MatrixXd& out) const {
  const int nv = rig_.numVertices();
  out = rig_.neutral;
  for (int v = 0; v < nv; ++v) {
    double x = 0, y = 0, z = 0;
    forEachWeight(v, [&](int i, float p) {
      const int a = labels.poseA(w.labels[i]), b = labels.poseB(w.labels[i]);
      const double ca = p * w.wa[i], cb = p * w.wb[i];
      const auto& da = rig_.deltas[a];
      const auto& db = rig_.deltas[b];
      x += ca * da(v, 0) + cb * db(v, 0);
      y += ca * da(v, 1) + cb * db(v, 1);
      z += ca * da(v, 2) + cb * db(v, 2);
    });
    out(v, 0) += x;
    out(v, 1) += y;
    out(v, 2) += z;
  }
}

Eigen::MatrixXd Blender::blendVertices(const LabelSet& labels, const FeatureWeights& w,
                                       const std::vector<int>& vertices) const {
  Eigen::MatrixXd out(vertices.size(), 3);
  for (size_t k = 0; k < vertices.size(); ++k) {
    const int v = vertices[k];
    Eigen::RowVector3d p = rig_.neutral.row(v);
    forEachWeight(v, [&](int i, float phi) {
      const int a = labels.poseA(w.labels[i]), b = labels.poseB(w.labels[i]);
      p += phi * w.wa[i] * rig_.deltas[a].row(v) + phi * w.wb[i] * rig_.deltas[b].row(v);
    });
    out.row(static_cast<Eigen::Index>(k)) = p;
  }
  return out;
}

Eigen::VectorXf Blender::poseWeightField(const LabelSet& labels, const FeatureWeights& w, int pose) const {
  Eigen::VectorXf field = Eigen::VectorXf::Zero(rig_.numVertices());
  for (int v = 0; v < rig_.numVertices(); ++v)
    forEachWeight(v, [&](int i, float phi) {
      if (labels.poseA(w.labels[i]) == pose) field[v] += phi * w.wa[i];
      if (labels.poseB(w.labels[i]) == pose) field[v] += phi * w.wb[i];
    });
  return field;
}

Eigen::VectorXd Blender::meanPoseWeights(const LabelSet& labels, const FeatureWeights& w) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(labels.numPoses());
  for (size_t i = 0; i < meanPhi_.size(); ++i) {
    out[labels.poseA(w.labels[i])] += meanPhi_[i] * w.wa[i];
    out[labels.poseB(w.labels[i])] += meanPhi_[i] * w.wb[i];
  }
  return out;
}

int Blender::dominantFeature(int v) const {
  int best = -1;
  float bestPhi = -1.0f;
  forEachWeight(v, [&](int i, float p) {
    if (p > bestPhi) bestPhi = p, best = i;
  });
  return best;
}

}  // namespace blendmap::core
