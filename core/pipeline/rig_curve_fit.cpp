#include "core/pipeline/rig_curve_fit.h"

#include "core/util/error.h"

namespace blendmap::core {

namespace {
const std::vector<int>& checkedVertices(const Rig& rig, const std::vector<int>& vertices) {
  for (int v : vertices)
    if (v < 0 || v >= rig.numVertices())
      throw Error("internal: rig curve fit on vertex " + std::to_string(v) + " of a rig with " +
                  std::to_string(rig.numVertices()) + " vertices");
  return vertices;
}
}  // namespace

RigCurveFit::RigCurveFit(const Rig& rig, std::vector<int> vertices, const RigCurveFitOptions& options)
    : rig_(rig), vertices_(std::move(vertices)), options_(options), fit_(rig, checkedVertices(rig, vertices_)) {
  if (!(options.lower <= options.upper)) throw Error("the rig curve bounds must satisfy lower <= upper");
}

Eigen::MatrixXd RigCurveFit::displacement(const Eigen::MatrixXd& mesh) const {
  if (mesh.rows() != rig_.numVertices() || mesh.cols() != 3)
    throw Error("internal: rig curve fit of a mesh with " + std::to_string(mesh.rows()) + " vertices on a rig with " +
                std::to_string(rig_.numVertices()));
  Eigen::MatrixXd d(vertices_.size(), 3);
  for (size_t i = 0; i < vertices_.size(); ++i) d.row(i) = mesh.row(vertices_[i]) - rig_.neutral.row(vertices_[i]);
  return d;
}

RigCurveFitResult RigCurveFit::fit(const Eigen::MatrixXd& mesh, Eigen::VectorXd& w) const {
  PoseWeightFitOptions o;
  o.lower = options_.lower;
  o.upper = options_.upper;
  const PoseWeightFitResult r = fit_.fit(displacement(mesh), nullptr, o, w);
  RigCurveFitResult out = residual(mesh, w);
  out.converged = r.stats.converged;
  return out;
}

RigCurveFitResult RigCurveFit::residual(const Eigen::MatrixXd& mesh, const Eigen::VectorXd& w) const {
  if (w.size() != numPoses()) throw Error("internal: rig curve residual with the wrong number of weights");
  const Eigen::MatrixXd d = displacement(mesh);
  RigCurveFitResult out;
  out.vertices = static_cast<int>(vertices_.size());
  for (size_t i = 0; i < vertices_.size(); ++i)
    out.sumSquares += (fit_.basis(static_cast<int>(i)) * w - d.row(i).transpose()).squaredNorm();
  return out;
}

}  // namespace blendmap::core
