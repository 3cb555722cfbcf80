#include "core/formats/rig_weld.h"

#include <algorithm>
#include <numeric>

namespace blendmap::core {

namespace {

int findRoot(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

}  // namespace

WeldResult weldRig(Rig& rig, const WeldOptions& options) {
  const int nv = rig.numVertices();
  WeldResult out;
  out.newIndex.resize(nv);
  if (nv == 0) return out;
  const double eps = options.tolerance * std::max(rig.diagonal(), 1e-300);
  std::vector<int> order(nv);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return rig.neutral(a, 0) < rig.neutral(b, 0); });
  auto same = [&](int a, int b) {
    if ((rig.neutral.row(a) - rig.neutral.row(b)).cwiseAbs().maxCoeff() > eps) return false;
    for (const Eigen::MatrixXd& d : rig.deltas)
      if ((d.row(a) - d.row(b)).cwiseAbs().maxCoeff() > eps) return false;
    return true;
  };
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  // Sweep over x: only vertices within eps in x can coincide.
  for (int i = 0; i < nv; ++i)
    for (int j = i + 1; j < nv && rig.neutral(order[j], 0) - rig.neutral(order[i], 0) <= eps; ++j)
      if (same(order[i], order[j])) {
        const int a = findRoot(parent, order[i]), b = findRoot(parent, order[j]);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
  std::vector<int> rootIndex(nv, -1);
  std::vector<int> kept;
  for (int v = 0; v < nv; ++v) {
    const int r = findRoot(parent, v);
    if (rootIndex[r] < 0) rootIndex[r] = static_cast<int>(kept.size()), kept.push_back(v);
    out.newIndex[v] = rootIndex[r];
  }
  out.welded = nv - static_cast<int>(kept.size());
  if (out.welded == 0) return out;
  auto gather = [&](const Eigen::MatrixXd& m) {
    Eigen::MatrixXd g(static_cast<Eigen::Index>(kept.size()), 3);
    for (size_t k = 0; k < kept.size(); ++k) g.row(static_cast<Eigen::Index>(k)) = m.row(kept[k]);
    return g;
  };
  rig.neutral = gather(rig.neutral);
  for (Eigen::MatrixXd& d : rig.deltas) d = gather(d);
  std::vector<int> offsets{0}, indices;
  for (int f = 0; f + 1 < static_cast<int>(rig.faceOffsets.size()); ++f) {
    std::vector<int> face;
    for (int k = rig.faceOffsets[f]; k < rig.faceOffsets[f + 1]; ++k) {
      const int v = out.newIndex[rig.faceIndices[k]];
      if (face.empty() || face.back() != v) face.push_back(v);
    }
    while (face.size() > 1 && face.front() == face.back()) face.pop_back();
    std::vector<int> distinct = face;
    std::sort(distinct.begin(), distinct.end());
    if (std::unique(distinct.begin(), distinct.end()) - distinct.begin() < 3) continue;
    indices.insert(indices.end(), face.begin(), face.end());
    offsets.push_back(static_cast<int>(indices.size()));
  }
  rig.faceOffsets = std::move(offsets);
  rig.faceIndices = std::move(indices);
  return out;
}

}  // namespace blendmap::core
