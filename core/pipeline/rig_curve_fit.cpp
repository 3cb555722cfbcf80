#include "core/pipeline/rig_curve_fit.h"

#include "core/math/bounded_qp.h"
#include "core/util/error.h"

namespace blendmap::core {

RigCurveFit::RigCurveFit(const Rig& rig, std::vector<int> vertices, const RigCurveFitOptions& options)
    : rig_(rig), vertices_(std::move(vertices)), options_(options) {
  if (!(options.lower <= options.upper)) throw Error("the rig curve bounds must satisfy lower <= upper");
  const int np = rig.numPoses();
  A_.resize(3 * static_cast<Eigen::Index>(vertices_.size()), np);
  for (size_t i = 0; i < vertices_.size(); ++i) {
    const int v = vertices_[i];
    if (v < 0 || v >= rig.numVertices())
      throw Error("internal: rig curve fit on vertex " + std::to_string(v) + " of a rig with " +
                  std::to_string(rig.numVertices()) + " vertices");
    for (int p = 0; p < np; ++p)
      for (int k = 0; k < 3; ++k) A_(3 * static_cast<Eigen::Index>(i) + k, p) = rig.deltas[p](v, k);
  }
  H_ = Eigen::MatrixXd::Zero(np, np);
  H_.selfadjointView<Eigen::Lower>().rankUpdate(A_.transpose());
  H_.triangularView<Eigen::StrictlyUpper>() = H_.transpose();
}

Eigen::VectorXd RigCurveFit::displacement(const Eigen::MatrixXd& mesh) const {
  if (mesh.rows() != rig_.numVertices() || mesh.cols() != 3)
    throw Error("internal: rig curve fit of a mesh with " + std::to_string(mesh.rows()) + " vertices on a rig with " +
                std::to_string(rig_.numVertices()));
  Eigen::VectorXd r(3 * static_cast<Eigen::Index>(vertices_.size()));
  for (size_t i = 0; i < vertices_.size(); ++i)
    for (int k = 0; k < 3; ++k)
      r[3 * static_cast<Eigen::Index>(i) + k] = mesh(vertices_[i], k) - rig_.neutral(vertices_[i], k);
  return r;
}

RigCurveFitResult RigCurveFit::fit(const Eigen::MatrixXd& mesh, Eigen::VectorXd& w) const {
  const Eigen::VectorXd r = displacement(mesh);
  const Eigen::VectorXd g = A_.transpose() * r;
  const int np = numPoses();
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(np, options_.lower);
  const Eigen::VectorXd hi = Eigen::VectorXd::Constant(np, options_.upper);
  // min |A w - r|^2 is the QP 1/2 w^T H w - g^T w; solveBoundedQp warm-starts from w when it has P entries.
  const BoundedQpStats stats = solveBoundedQp(H_, g, lo, hi, w);
  RigCurveFitResult out;
  out.vertices = static_cast<int>(vertices_.size());
  // |A w - r|^2 from the normal equations saves a second pass over A (the pass is memory-bound: A is 24 P bytes per
  // vertex); where that difference cancels to rounding (an exact blendshape sum), it is recomputed directly.
  const double rr = r.squaredNorm();
  out.sumSquares = w.dot(H_ * w) - 2.0 * g.dot(w) + rr;
  if (!(out.sumSquares > 1e-6 * rr)) out.sumSquares = (A_ * w - r).squaredNorm();
  out.converged = stats.converged;
  return out;
}

RigCurveFitResult RigCurveFit::residual(const Eigen::MatrixXd& mesh, const Eigen::VectorXd& w) const {
  if (w.size() != numPoses()) throw Error("internal: rig curve residual with the wrong number of weights");
  RigCurveFitResult out;
  out.vertices = static_cast<int>(vertices_.size());
  out.sumSquares = (A_ * w - displacement(mesh)).squaredNorm();
  return out;
}

}  // namespace blendmap::core
