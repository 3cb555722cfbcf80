#include "core/align/pose_weight_fit.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"

namespace blendmap::core {

PoseWeightFit::PoseWeightFit(const Rig& rig, const std::vector<int>& vertices) : numPoses_(rig.numPoses()) {
  D_.reserve(vertices.size());
  Hfull_ = Eigen::MatrixXd::Zero(numPoses_, numPoses_);
  for (int v : vertices) {
    Eigen::MatrixXd D(3, numPoses_);
    for (int p = 0; p < numPoses_; ++p) D.col(p) = rig.deltas[p].row(v).transpose();
    Hfull_.noalias() += D.transpose() * D;
    D_.push_back(std::move(D));
  }
}

PoseWeightFitResult PoseWeightFit::fit(const Eigen::MatrixXd& displacement, const Eigen::VectorXd* previous,
                                       const PoseWeightFitOptions& options, Eigen::VectorXd& w) const {
  if (!(options.lower <= options.upper)) throw Error("the pose weight bounds must satisfy lower <= upper");
  if (!(options.temporal >= 0.0) || !std::isfinite(options.temporal))
    throw Error("the temporal weight of the pose weight fit must be finite and non-negative");
  if (!(options.l1 >= 0.0) || !std::isfinite(options.l1) || !(options.l2 >= 0.0) || !std::isfinite(options.l2))
    throw Error("the L1 and L2 weights of the pose weight fit must be finite and non-negative");
  if (options.l1 > 0.0 && options.lower < 0.0)
    throw Error("the L1 term of the pose weight fit needs weights bounded below by 0 (it is linear only there)");
  const int nm = numMarkers();
  if (displacement.rows() != nm) throw Error("internal: pose weight fit with the wrong number of markers");
  Eigen::MatrixXd H = Hfull_;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(numPoses_);
  double c = 0.0;
  PoseWeightFitResult out;
  for (int i = 0; i < nm; ++i) {
    if (std::isnan(displacement(i, 0))) {
      H.noalias() -= D_[i].transpose() * D_[i];
      continue;
    }
    const Eigen::Vector3d r = displacement.row(i).transpose();
    g.noalias() += D_[i].transpose() * r;
    c += r.squaredNorm();
    ++out.present;
  }
  const int present = out.present;
  const double s = options.sigma2 > 0.0 ? (present > 0 ? 1.0 / (present * options.sigma2) : 0.0) : 1.0;
  // The data term is s |A w - r|^2 = s (w^T H w - 2 g^T w + c). As 1/2 w^T H' w - g'^T w (dropping constants):
  // H' = 2 s H + 2 lambda I + 2 l2 I, g' = 2 s g + 2 lambda w_prev - l1 1. (Scaling by 2 is exact, so s = 1 solves
  // H w = g's QP bit for bit; without regularisation the ridge and offset are not added, so the QP is unchanged.)
  const bool temporal = previous && previous->size() == numPoses_ && options.temporal > 0.0;
  Eigen::MatrixXd Hq = (2.0 * s) * H;
  Eigen::VectorXd gq = (2.0 * s) * g;
  if (temporal) {
    Hq.diagonal().array() += 2.0 * options.temporal;
    gq += 2.0 * options.temporal * *previous;
  }
  if (options.l2 > 0.0) Hq.diagonal().array() += 2.0 * options.l2;
  if (options.l1 > 0.0) gq.array() -= options.l1;
  if (w.size() != numPoses_)
    w = previous && previous->size() == numPoses_ ? *previous : Eigen::VectorXd::Zero(numPoses_);
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(numPoses_, options.lower);
  const Eigen::VectorXd hi = Eigen::VectorXd::Constant(numPoses_, options.upper);
  out.stats.converged = true;
  if (present > 0 || temporal) out.stats = solveBoundedQp(Hq, gq, lo, hi, w);
  out.dataCost = present > 0 ? std::max(0.0, s * (w.dot(H * w) - 2.0 * g.dot(w) + c)) : 0.0;
  out.temporalCost = temporal ? options.temporal * (w - *previous).squaredNorm() : 0.0;
  out.regularisationCost = options.l1 * w.sum() + options.l2 * w.squaredNorm();
  return out;
}

}  // namespace blendmap::core
