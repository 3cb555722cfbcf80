#include "core/retarget/global_solver.h"

#include <cmath>

#include "core/util/error.h"

namespace blendmap::core {

GlobalSolver::GlobalSolver(const Rig& rig, const std::vector<int>& featureVertices, double sigma2)
    : sigma2_(sigma2), fit_(rig, featureVertices) {
  if (!(sigma2 > 0.0)) throw Error("internal: the global solver needs sigma^2 > 0");
}

BoundedQpStats GlobalSolver::solveFrame(const Eigen::MatrixXd& displacement, const Eigen::VectorXd* previous,
                                        const GlobalSolveOptions& options, Eigen::VectorXd& w, double* dataCost,
                                        double* temporalCost, double* regularisationCost) const {
  if (!(options.lower <= options.upper)) throw Error("the global solver's weight bounds must satisfy lower <= upper");
  if (!(options.temporal >= 0.0) || !std::isfinite(options.temporal))
    throw Error("the global solver's temporal weight must be finite and non-negative");
  if (displacement.rows() != fit_.numMarkers()) throw Error("internal: global solve with the wrong number of features");
  PoseWeightFitOptions fit;
  fit.lower = options.lower;
  fit.upper = options.upper;
  fit.temporal = options.temporal;
  fit.sigma2 = sigma2_;
  if (options.regularisation != GlobalRegularisation::Off) {
    fit.l1 = options.l1;
    fit.l2 = options.l2;
  }
  const PoseWeightFitResult r = fit_.fit(displacement, previous, fit, w);
  if (dataCost) *dataCost = r.dataCost;
  if (temporalCost) *temporalCost = r.temporalCost;
  if (regularisationCost) *regularisationCost = r.regularisationCost;
  return r.stats;
}

int countActivePoses(const Eigen::VectorXd& w, double threshold) {
  int n = 0;
  for (Eigen::Index p = 0; p < w.size(); ++p) n += w[p] > threshold;
  return n;
}

}  // namespace blendmap::core
