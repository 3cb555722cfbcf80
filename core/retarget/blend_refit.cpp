#include "core/retarget/blend_refit.h"

#include <cmath>

#include "core/math/bounded_qp.h"

namespace blendmap::core {

BlendRefit::BlendRefit(const Rig& rig, const PoseSetBlender& blender, const FeatureGraph& graph,
                       const std::vector<int>& featureVertices, double sigma2)
    : rig_(rig), blender_(blender), graph_(graph), sigma2_(sigma2), vertices_(featureVertices) {}

int BlendRefit::refit(const Eigen::MatrixXd& displacement, PoseSetWeights& sets, const BlendRefitOptions& o,
                      const PoseSetWeights* previous) const {
  const int nf = static_cast<int>(vertices_.size()), k = sets.k;
  const int n = nf * k;
  int present = 0;
  for (int m = 0; m < nf; ++m) present += !std::isnan(displacement(m, 0));
  if (present == 0 || n == 0) return 0;
  const double s = 1.0 / (present * sigma2_);
  const double mu = o.regularisation / nf;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n), x0(n);
  for (int j = 0; j < n; ++j) x0[j] = sets.weights[j];
  std::vector<int> cols;
  std::vector<std::tuple<int, int, double>> coefs;
  Eigen::MatrixXd J;
  for (int m = 0; m < nf; ++m) {
    if (std::isnan(displacement(m, 0))) continue;
    const int v = vertices_[m];
    blender_.coefficients(sets, v, coefs);
    cols.clear();
    J.resize(3, static_cast<Eigen::Index>(coefs.size()));
    int c = 0;
    for (const auto& [i, q, coef] : coefs) {
      cols.push_back(i * k + q);
      J.col(c++) = coef * rig_.deltas[sets.poses[static_cast<size_t>(i) * k + q]].row(v).transpose();
    }
    const Eigen::Vector3d r = displacement.row(m).transpose();
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd Jtr = J.transpose() * r;
    for (size_t a = 0; a < cols.size(); ++a) {
      g[cols[a]] += 2.0 * s * Jtr[a];
      for (size_t b = 0; b < cols.size(); ++b) H(cols[a], cols[b]) += 2.0 * s * JtJ(a, b);
    }
  }
  H.diagonal().array() += 2.0 * mu;
  if (o.smoothness > 0.0) {
    const double ls = 2.0 * o.smoothness / nf;
    for (const auto& [i, j] : graph_.edges)
      for (int q = 0; q < k; ++q)
        for (int r = 0; r < k; ++r) {
          if (sets.poses[static_cast<size_t>(i) * k + q] != sets.poses[static_cast<size_t>(j) * k + r]) continue;
          const int a = i * k + q, b = j * k + r;
          H(a, a) += ls, H(b, b) += ls, H(a, b) -= ls, H(b, a) -= ls;
        }
  }
  g += 2.0 * mu * x0;
  if (o.temporal > 0.0 && previous && previous->numFeatures() == nf) {
    const double lw = 2.0 * o.temporal / nf;
    const int kp = previous->k;
    for (int i = 0; i < nf; ++i)
      for (int q = 0; q < k; ++q)
        for (int r = 0; r < kp; ++r) {
          if (sets.poses[static_cast<size_t>(i) * k + q] != previous->poses[static_cast<size_t>(i) * kp + r]) continue;
          H(i * k + q, i * k + q) += lw;
          g[i * k + q] += lw * previous->weights[static_cast<size_t>(i) * kp + r];
        }
  }
  Eigen::VectorXd x = x0;
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(n), hi = Eigen::VectorXd::Ones(n);
  const int sweeps = solveBoundedQpGaussSeidel(H, g, lo, hi, x, o.maxSweeps, o.tolerance);
  for (int j = 0; j < n; ++j) sets.weights[j] = static_cast<float>(x[j]);
  return sweeps;
}

}  // namespace blendmap::core
