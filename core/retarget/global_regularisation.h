#pragma once
// Choosing the global solve's regularisation on the take itself: K-fold cross-validation over the feature markers.
//
// The global solve (global_solver.h) fits one weight per pose to all markers; on a performer who is not the rig it
// over-fits (far markers pay for near ones' fit). Its L1 (sparsity) and L2 (towards the neutral) weights l1, l2 are
// chosen here the way published inverse-rig solvers choose theirs, by how well a solve predicts markers it did not
// see. The feature markers are split into K folds (feature i in fold i mod K). For every (l1, l2) of a small log
// grid (0 included on both axes) and every fold, a subsample of the take's frames is solved from the other folds'
// markers, with the temporal term and bounds of the solve as configured, and the fold's markers are predicted by
// the rig with the solved weights: P0(v) + sum_p w_p delta_p(v) against P0(v) + r. The CV error is the RMS of those
// predictions over every fold, frame and present fold marker (rig units); the grid point with the lowest error wins
// (ties: the smaller regularisation, by grid position). Markers hidden from the solve (--holdout) are not features,
// so they never take part.
//
// The grid is relative to the take, so one grid serves every rig, take and cost normalisation: l2 = f2 * s2 with
// s2 the mean diagonal of the normalised data term's Hessian (1 / (F sigma^2)) sum_m D_m^T D_m over all F features
// (l2 = s2 is a ridge as strong as an average pose's own curvature), and l1 = f1 * s1 with s1 the median over the
// sampled frames of max_p 2 (1 / (M sigma^2)) (sum_m D_m^T r_m)_p, the smallest l1 that sets every weight of a frame
// to 0 when no temporal term holds it. The result states the absolute values (what --global-l1 / --global-l2 take).
//
// Subsample: at most `maxFrames` frames. Without a temporal term they are evenly spaced single frames; with one,
// evenly spaced runs of `chunkFrames` consecutive frames solved causally within each run, so the temporal term
// acts as it does in the full solve. Cost: grid points x folds x frames small QPs (ICT-FaceKit, 57 poses, the
// default 7 x 9 grid, 5 folds, 150 frames: about 47,000 QPs of ~0.02 ms, a second), once per take.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/formats/rig.h"
#include "core/retarget/global_solver.h"
#include "core/solve/visitor.h"

namespace blendmap::core {

struct GlobalRegularisationOptions {
  /// K: the number of marker folds (feature i is in fold i mod K); fewer when there are fewer features.
  int folds = 5;
  /// Cap on the frames solved per grid point and fold (all frames of a shorter take).
  int maxFrames = 150;
  /// With a temporal term: consecutive frames per evenly spaced run of the subsample (see the header comment).
  int chunkFrames = 30;
  /// The l1 grid, in units of the take's l1 scale s1 (ascending, starting at 0).
  std::vector<double> l1Factors = {0.0, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0};
  /// The l2 grid, in units of the take's l2 scale s2 (ascending, starting at 0).
  std::vector<double> l2Factors = {0.0, 0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0};
  /// Threads over folds (0 = hardware concurrency).
  int threads = 0;
};

/// What the cross-validation found. RMS values are in rig units.
struct GlobalRegularisationResult {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  bool crossValidated = false;          ///< false: too few features or frames (`reason` says which); l1 = l2 = 0
  std::string reason;                   ///< why there was no cross-validation ("" when there was)
  double l1 = 0.0, l2 = 0.0;            ///< the chosen weights (absolute, normalised units)
  double cvRms = kNone;                 ///< CV error at the chosen weights
  double cvRmsOff = kNone;              ///< CV error at l1 = l2 = 0 (the plain solve)
  double cvRmsDoNothing = kNone;        ///< RMS of the fold markers' target displacements (the neutral's error)
  double l1Scale = 0.0, l2Scale = 0.0;  ///< s1, s2 of the header comment
  std::vector<double> l1Grid, l2Grid;   ///< the grid (absolute values)
  Eigen::MatrixXd cvRmsGrid;            ///< l1Grid.size() by l2Grid.size(): the CV error of each grid point
  int folds = 0;                        ///< folds used
  int frames = 0;                       ///< frames solved per grid point and fold
  double ms = 0.0;                      ///< wall time of the cross-validation, milliseconds
};

/// Cross-validates l1 and l2 for the global solve of a take. `featureVertices[i]` is the rig vertex of feature i;
/// `sigma2` the cost normalisation (PatchCostModel::sigma2()); `featureDisplacement(f)` the F by 3 target
/// displacements of frame f in [0, numFrames) (NaN rows missing). `solve` gives the temporal term and bounds (its
/// own l1, l2 and mode are ignored). After each grid point of the folds the calling thread runs, `visitor->sweep(-1,
/// gridPoint, 0)` is asked whether to go on (frame index -1: not a frame of the take; the visitor's frame() is never
/// called); false throws Cancelled. Throws Error for options out of range (no folds, an empty or unsorted grid).
GlobalRegularisationResult crossValidateGlobalRegularisation(
    const Rig& rig, const std::vector<int>& featureVertices, double sigma2, int numFrames,
    const std::function<Eigen::MatrixXd(int)>& featureDisplacement, const GlobalSolveOptions& solve,
    const GlobalRegularisationOptions& options = {}, SolveVisitor* visitor = nullptr);

/// The frames the cross-validation solves, as runs [first, first + length) solved causally within each run.
std::vector<std::pair<int, int>> regularisationFrameRuns(int numFrames, bool temporal,
                                                         const GlobalRegularisationOptions& options);

}  // namespace blendmap::core
