#include "core/retarget/global_solver.h"

#include <cmath>

#include "core/util/error.h"

namespace blendmap::core {

GlobalSolver::GlobalSolver(const Rig& rig, const std::vector<int>& featureVertices, double sigma2)
    : numPoses_(rig.numPoses()), sigma2_(sigma2) {
  if (!(sigma2 > 0.0)) throw Error("internal: the global solver needs sigma^2 > 0");
  D_.reserve(featureVertices.size());
  Hfull_ = Eigen::MatrixXd::Zero(numPoses_, numPoses_);
  for (int v : featureVertices) {
    Eigen::MatrixXd D(3, numPoses_);
    for (int p = 0; p < numPoses_; ++p) D.col(p) = rig.deltas[p].row(v).transpose();
    Hfull_.noalias() += D.transpose() * D;
    D_.push_back(std::move(D));
  }
}

BoundedQpStats GlobalSolver::solveFrame(const Eigen::MatrixXd& displacement, const Eigen::VectorXd* previous,
                                        const GlobalSolveOptions& options, Eigen::VectorXd& w, double* dataCost,
                                        double* temporalCost) const {
  if (!(options.lower <= options.upper)) throw Error("the global solver's weight bounds must satisfy lower <= upper");
  if (!(options.temporal >= 0.0) || !std::isfinite(options.temporal))
    throw Error("the global solver's temporal weight must be finite and non-negative");
  const int nf = static_cast<int>(D_.size());
  if (displacement.rows() != nf) throw Error("internal: global solve with the wrong number of features");
  Eigen::MatrixXd H = Hfull_;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(numPoses_);
  double c = 0.0;
  int present = 0;
  for (int i = 0; i < nf; ++i) {
    if (std::isnan(displacement(i, 0))) {
      H.noalias() -= D_[i].transpose() * D_[i];
      continue;
    }
    const Eigen::Vector3d r = displacement.row(i).transpose();
    g.noalias() += D_[i].transpose() * r;
    c += r.squaredNorm();
    ++present;
  }
  const double s = present > 0 ? 1.0 / (present * sigma2_) : 0.0;
  // The data term is s |A w - r|^2 = s (w^T H w - 2 g^T w + c). As 1/2 w^T H' w - g'^T w (dropping constants):
  // H' = 2 s H + 2 lambda I, g' = 2 s g + 2 lambda w_prev.
  const bool temporal = previous && previous->size() == numPoses_ && options.temporal > 0.0;
  Eigen::MatrixXd Hq = (2.0 * s) * H;
  Eigen::VectorXd gq = (2.0 * s) * g;
  if (temporal) {
    Hq.diagonal().array() += 2.0 * options.temporal;
    gq += 2.0 * options.temporal * *previous;
  }
  if (w.size() != numPoses_)
    w = previous && previous->size() == numPoses_ ? *previous : Eigen::VectorXd::Zero(numPoses_);
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(numPoses_, options.lower);
  const Eigen::VectorXd hi = Eigen::VectorXd::Constant(numPoses_, options.upper);
  BoundedQpStats stats;
  stats.converged = true;
  if (present > 0 || temporal) stats = solveBoundedQp(Hq, gq, lo, hi, w);
  if (dataCost) *dataCost = present > 0 ? std::max(0.0, s * (w.dot(H * w) - 2.0 * g.dot(w) + c)) : 0.0;
  if (temporalCost) *temporalCost = temporal ? options.temporal * (w - *previous).squaredNorm() : 0.0;
  return stats;
}

int countActivePoses(const Eigen::VectorXd& w, double threshold) {
  int n = 0;
  for (Eigen::Index p = 0; p < w.size(); ++p) n += w[p] > threshold;
  return n;
}

}  // namespace blendmap::core
