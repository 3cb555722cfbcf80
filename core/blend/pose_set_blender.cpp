#include "core/blend/pose_set_blender.h"

#include <algorithm>

namespace blendmap::core {

PoseSetBlender::PoseSetBlender(const Rig& rig, const MeshTopology& topology, const Blender& blender,
                               const std::vector<int>& featureVertices, const PoseSetBlendOptions& options)
    : rig_(rig), blender_(blender), options_(options) {
  const int nv = rig.numVertices(), nf = static_cast<int>(featureVertices.size()), np = rig.numPoses();
  offSurface_.assign(nv, 0);
  if (options.consensusOffSurface) {
    int count = 0;
    const std::vector<int> comp = topology.components(&count);
    std::vector<char> hasFeature(count, 0);
    for (int v : featureVertices) hasFeature[comp[v]] = 1;
    // Also the parts of the featured surface that no feature reaches within the blend's cut-off (3 sigma; the mouth
    // socket behind the lips): method.md's blend gives them the nearest features in space.
    std::vector<double> dist;
    std::vector<int> owner;
    geodesicVoronoi(topology, featureVertices, dist, owner, 3.0 * blender.sigma());
    for (int v = 0; v < nv; ++v) offSurface_[v] = !hasFeature[comp[v]] || owner[v] < 0;
  }
  influence_.resize(nf, np);
  for (int i = 0; i < nf; ++i)
    for (int p = 0; p < np; ++p) influence_(i, p) = rig.deltas[p].row(featureVertices[i]).squaredNorm();
}

Eigen::VectorXd PoseSetBlender::consensus(const PoseSetWeights& sets) const {
  const int np = rig_.numPoses(), k = sets.k;
  Eigen::VectorXd num = Eigen::VectorXd::Zero(np), den = Eigen::VectorXd::Zero(np);
  for (int i = 0; i < sets.numFeatures(); ++i)
    for (int q = 0; q < k; ++q) {
      const size_t at = static_cast<size_t>(i) * k + q;
      const int p = sets.poses[at];
      num[p] += influence_(i, p) * sets.weights[at];
      den[p] += influence_(i, p);
    }
  for (int p = 0; p < np; ++p) num[p] = den[p] > 0 ? num[p] / den[p] : 0.0;
  return num;
}

void PoseSetBlender::vertexWeights(const PoseSetWeights& sets, int v, std::vector<std::pair<int, double>>& out) const {
  const int k = sets.k;
  const size_t first = out.size();
  if (options_.mode == SetBlendMode::Partition) {
    blender_.forEachWeight(v, [&](int i, float phi) {
      for (int q = 0; q < k; ++q) {
        const size_t at = static_cast<size_t>(i) * k + q;
        out.emplace_back(sets.poses[at], phi * sets.weights[at]);
      }
    });
    return;
  }
  // PerPose: accumulate numerator and the phi of the features holding each pose.
  std::vector<std::tuple<int, double, double>> acc;  // pose, sum phi w, sum phi
  blender_.forEachWeight(v, [&](int i, float phi) {
    for (int q = 0; q < k; ++q) {
      const size_t at = static_cast<size_t>(i) * k + q;
      const int p = sets.poses[at];
      auto it = std::find_if(acc.begin(), acc.end(), [&](const auto& t) { return std::get<0>(t) == p; });
      if (it == acc.end())
        acc.emplace_back(p, phi * sets.weights[at], phi);
      else
        std::get<1>(*it) += phi * sets.weights[at], std::get<2>(*it) += phi;
    }
  });
  for (const auto& [p, num, den] : acc)
    if (den > 0) out.emplace_back(p, num / den);
  (void)first;
}

void PoseSetBlender::blend(const PoseSetWeights& sets, Eigen::MatrixXd& out) const {
  const int nv = rig_.numVertices();
  out = rig_.neutral;
  Eigen::VectorXd c;
  if (options_.consensusOffSurface) c = consensus(sets);
  std::vector<std::pair<int, double>> w;
  for (int v = 0; v < nv; ++v) {
    Eigen::RowVector3d d = Eigen::RowVector3d::Zero();
    if (offSurface_[v]) {
      for (int p = 0; p < c.size(); ++p)
        if (c[p] != 0.0) d += c[p] * rig_.deltas[p].row(v);
    } else {
      w.clear();
      vertexWeights(sets, v, w);
      for (const auto& [p, x] : w)
        if (x != 0.0) d += x * rig_.deltas[p].row(v);
    }
    out.row(v) += d;
  }
}

Eigen::VectorXd PoseSetBlender::meanPoseWeights(const PoseSetWeights& sets, const std::vector<int>& vertices) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(rig_.numPoses());
  Eigen::VectorXd c;
  if (options_.consensusOffSurface) c = consensus(sets);
  std::vector<std::pair<int, double>> w;
  for (int v : vertices) {
    if (offSurface_[v]) {
      out += c;
      continue;
    }
    w.clear();
    vertexWeights(sets, v, w);
    for (const auto& [p, x] : w) out[p] += x;
  }
  if (!vertices.empty()) out /= static_cast<double>(vertices.size());
  return out;
}

void PoseSetBlender::coefficients(const PoseSetWeights& sets, int v,
                                  std::vector<std::tuple<int, int, double>>& out) const {
  out.clear();
  const int k = sets.k;
  blender_.forEachWeight(v, [&](int i, float phi) {
    for (int q = 0; q < k; ++q) out.emplace_back(i, q, phi);
  });
  if (options_.mode == SetBlendMode::PerPose) {
    // Divide by the phi of the features holding the same pose.
    for (auto& [i, q, coef] : out) {
      const int p = sets.poses[static_cast<size_t>(i) * k + q];
      double den = 0.0;
      blender_.forEachWeight(v, [&](int j, float phi) {
        for (int r = 0; r < k; ++r)
          if (sets.poses[static_cast<size_t>(j) * k + r] == p) den += phi;
      });
      coef = den > 0 ? coef / den : 0.0;
    }
  }
}

}  // namespace blendmap::core
