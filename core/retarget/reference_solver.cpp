#include "core/retarget/reference_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/math/pose_pair_qp.h"

namespace blendmap::core {

ReferenceSolver::ReferenceSolver(const Rig& rig, const std::vector<int>& featureVertices, const FeatureGraph& graph,
                                 const CostOptions& cost, double takeSigma2)
    : rig_(rig), vertices_(featureVertices), cost_(cost), numPoses_(rig.numPoses()) {
  const int nf = static_cast<int>(featureVertices.size());
  double sum = 0.0;
  for (int v : vertices_)
    for (int p = 0; p < numPoses_; ++p) sum += rig.deltas[p].row(v).squaredNorm();
  sigma2_ = nf > 0 ? sum / (static_cast<double>(nf) * numPoses_) : 1.0;
  sigma2_ = effectiveScale(cost.scale, takeSigma2, sigma2_, cost.takeFloor).sigma2;
  for (int a = 0; a < numPoses_; ++a)
    for (int b = a + 1; b < numPoses_; ++b) labels_.push_back({a, b});
  patches_.resize(nf);
  outgoing_.resize(nf);
  for (int i = 0; i < nf; ++i) {
    patches_[i] = graph.patch(i);
    for (int j : graph.neighbours[i]) {
      outgoing_[i].push_back(static_cast<int>(edges_.size()));
      edges_.push_back({i, j, -1, std::vector<double>(labels_.size(), 0.0)});
    }
  }
  for (Edge& e : edges_)
    for (int k : outgoing_[e.to])
      if (edges_[k].to == e.from) e.reverse = k;
  undirected_ = graph.edges;
}

std::vector<double> ReferenceSolver::unary(const Eigen::MatrixXd& displacement) const {
  const int nf = static_cast<int>(vertices_.size()), P = numPoses_;
  const size_t L = labels_.size();
  std::vector<double> out(nf * L, 0.0);
  for (int i = 0; i < nf; ++i) {
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(P, P);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(P);
    double c = 0.0;
    int present = 0;
    for (int j : patches_[i]) {
      if (std::isnan(displacement(j, 0))) continue;
      Eigen::MatrixXd D(3, P);
      for (int p = 0; p < P; ++p) D.col(p) = rig_.deltas[p].row(vertices_[j]).transpose();
      const Eigen::Vector3d r = displacement.row(j).transpose();
      G += D.transpose() * D;
      b += D.transpose() * r;
      c += r.squaredNorm();
      ++present;
    }
    if (present == 0) continue;
    const double scale = cost_.scale == CostScale::Raw ? 1.0 : 1.0 / (present * sigma2_);
    for (size_t l = 0; l < L; ++l) {
      const Label& t = labels_[l];
      out[i * L + l] =
          scale * fitPosePair<double>(G(t.a, t.a), G(t.a, t.b), G(t.b, t.b), b[t.a], b[t.b], c, cost_.domain).cost;
    }
  }
  return out;
}

ReferenceFrame ReferenceSolver::solveFrame(const Eigen::MatrixXd& displacement, const std::vector<int>& previous,
                                           double ks, double kt, const BpOptions& bp) {
  const int nf = static_cast<int>(vertices_.size()), P = numPoses_;
  const size_t L = labels_.size();
  const std::vector<double> u = unary(displacement);
  auto distance = [&](const Label& s, const Label& t) {
    return 2 - ((s.a == t.a) + (s.a == t.b) + (s.b == t.a) + (s.b == t.b));
  };
  std::vector<std::vector<double>> theta(nf, std::vector<double>(L));
  for (int i = 0; i < nf; ++i)
    for (size_t l = 0; l < L; ++l)
      theta[i][l] = u[i * L + l] + (previous.empty() ? 0.0 : kt * distance(labels_[l], labels_[previous[i]]));
  if (!bp.warmStart || ks == 0.0)
    for (Edge& e : edges_) std::fill(e.message.begin(), e.message.end(), 0.0);
  auto belief = [&](int i) {
    std::vector<double> b = theta[i];
    for (int k : outgoing_[i])
      for (size_t l = 0; l < L; ++l) b[l] += edges_[edges_[k].reverse].message[l];
    return b;
  };
  ReferenceFrame out;
  if (ks != 0.0 && !undirected_.empty()) {
    std::vector<double> A(P), h(L);
    auto send = [&](int i, double& change) {
      if (outgoing_[i].empty()) return;
      const std::vector<double> b = belief(i);
      for (int k : outgoing_[i]) {
        Edge& e = edges_[k];
        const std::vector<double>& in = edges_[e.reverse].message;
        std::fill(A.begin(), A.end(), std::numeric_limits<double>::infinity());
        double hmin = std::numeric_limits<double>::infinity();
        for (size_t l = 0; l < L; ++l) {
          h[l] = b[l] - in[l];
          A[labels_[l].a] = std::min(A[labels_[l].a], h[l]);
          A[labels_[l].b] = std::min(A[labels_[l].b], h[l]);
          hmin = std::min(hmin, h[l]);
        }
        std::vector<double> m(L);
        double mmin = std::numeric_limits<double>::infinity();
        for (size_t l = 0; l < L; ++l) {
          const Label& t = labels_[l];
          m[l] = std::min({h[l], ks + std::min(A[t.a], A[t.b]), 2.0 * ks + hmin});
          mmin = std::min(mmin, m[l]);
        }
        for (double& v : m) v -= mmin;
        if (bp.damping > 0.0) {
          for (size_t l = 0; l < L; ++l) m[l] = (1.0 - bp.damping) * m[l] + bp.damping * e.message[l];
          const double lo = *std::min_element(m.begin(), m.end());
          for (double& v : m) v -= lo;
        }
        for (size_t l = 0; l < L; ++l) change = std::max(change, std::fabs(m[l] - e.message[l]));
        e.message = std::move(m);
      }
    };
    for (int s = 0; s < bp.maxSweeps; ++s) {
      double change = 0.0;
      for (int i = 0; i < nf; ++i) send(i, change);
      for (int i = nf - 1; i >= 0; --i) send(i, change);
      out.sweeps = s + 1;
      if (change < bp.tolerance) break;
    }
  }
  out.labels.resize(nf);
  for (int i = 0; i < nf; ++i) {
    const std::vector<double> b = belief(i);
    out.labels[i] = static_cast<int>(std::min_element(b.begin(), b.end()) - b.begin());
  }
  for (int i = 0; i < nf; ++i) {
    out.energy += u[i * L + out.labels[i]];
    if (!previous.empty()) out.energy += kt * distance(labels_[out.labels[i]], labels_[previous[i]]);
  }
  for (const auto& [i, j] : undirected_) out.energy += ks * distance(labels_[out.labels[i]], labels_[out.labels[j]]);
  return out;
}

}  // namespace blendmap::core
