#pragma once
// Rig curves: the plain blendshape weights that best reproduce a blended mesh (issue 12, "curves that mean
// something").
//
// The local mapping blends different poses at different places on the face, so no single weight per pose
// reproduces its mesh exactly. What a user keys onto the rig's own blendShape node (or shape keys) is the weight
// vector w (P entries, each in [lower, upper]) whose plain blendshape sum comes closest to the blended mesh X
// (#V by 3) in least squares over a set of vertices (the rig's moving vertices):
//
//   minimise  sum_{v in vertices} |sum_p w_p delta_p(v) - (X(v) - P0(v))|^2     subject to  lower <= w_p <= upper
//
// This is the global solver's objective (align/pose_weight_fit.h) with every chosen vertex as a marker, and the same
// bounded QP solves it (math/bounded_qp.h, exact). Unlike the global solver no vertex is ever missing, so the pose
// deltas are kept as one dense 3#vertices by P matrix A and its P by P Gram matrix H = A^T A is formed once at
// construction; a frame only forms its right-hand side g = A^T r (one matrix-vector product over the vertices), and
// its residual from w^T H w - 2 g^T w + r^T r.

#include <Eigen/Core>
#include <vector>

#include "core/formats/rig.h"

namespace blendmap::core {

struct RigCurveFitOptions {
  /// Bounds of every pose weight (a rig's blendshape weights are keyed in [0, 1]).
  double lower = 0.0, upper = 1.0;
};

/// One frame's fit: the residual over the chosen vertices, in squared rig units.
struct RigCurveFitResult {
  double sumSquares = 0.0;  ///< sum over the vertices of |P0 + sum_p w_p delta_p - X|^2 at the solution
  int vertices = 0;         ///< how many vertices that sum runs over
  bool converged = true;    ///< the QP's KKT conditions hold at the returned weights
};

class RigCurveFit {
 public:
  /// Keeps the pose deltas at `vertices` (0-based rig vertex indices, e.g. Rig::movingVertices(); 24 P bytes per
  /// vertex) and their Gram matrix. Throws Error on bounds with lower > upper or a vertex outside the rig.
  RigCurveFit(const Rig& rig, std::vector<int> vertices, const RigCurveFitOptions& options = {});

  /// Fits the weights to one blended mesh `mesh` (#V by 3, rig units). `w` (P) warm-starts the solve when it has P
  /// entries (the previous frame's curves make it cheap), and holds the weights on exit.
  RigCurveFitResult fit(const Eigen::MatrixXd& mesh, Eigen::VectorXd& w) const;
  /// The residual of given weights `w` (P) against `mesh` over the vertices, computed directly (no normal
  /// equations, so an exact blendshape sum gives 0 to rounding).
  RigCurveFitResult residual(const Eigen::MatrixXd& mesh, const Eigen::VectorXd& w) const;

  const std::vector<int>& vertices() const { return vertices_; }
  int numPoses() const { return static_cast<int>(A_.cols()); }

 private:
  /// r (3#vertices): the mesh's displacement from the neutral at the vertices, x y z per vertex.
  Eigen::VectorXd displacement(const Eigen::MatrixXd& mesh) const;

  const Rig& rig_;
  std::vector<int> vertices_;
  RigCurveFitOptions options_;
  Eigen::MatrixXd A_;  ///< 3#vertices by P: row 3i+k is axis k of every pose's delta at vertices_[i]
  Eigen::MatrixXd H_;  ///< P by P: A^T A
};

}  // namespace blendmap::core
