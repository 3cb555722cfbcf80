#pragma once
// Local pose sets of three to six poses (a variant; the paper's sets are pairs): per-feature candidate lists pruned
// by a local bounded least-squares fit, costs from the exact set QP, and BP over the lists (solve/set_bp.h).
//
// Per frame and feature i (patch N_i, Gram G_i, projection b_i, c_i as in patch_costs.h):
//  1. Ranking: the bounded LSQ  min s_i |rho_i - D_i w|^2 + ridge |w|^2, 0 <= w <= 1, over all P poses; the
//     `candidatePoses` poses with the largest explained energy w_p^2 G_pp are kept.
//  2. Candidates: every k-subset of those poses, plus the set feature i and its neighbours chose on the previous
//     frame (so holding a set and agreeing with a neighbour are always possible).
//  3. Unary R_i(t): the exact QP of set t (math/pose_set_qp.h; Box or Simplex weights), normalised like the pair
//     costs (|present patch markers| sigma^2), so k_s and k_t mean what they mean for the paper's solver.
//  4. Labels: min-sum BP with S(s, t) = k - |s ∩ t| (or each feature alone when k_s = 0); weights: the chosen
//     candidates' QP weights.

#include <cstdint>
#include <vector>

#include "core/blend/pose_set_weights.h"
#include "core/model/patch_costs.h"
#include "core/solve/set_bp.h"

namespace blendmap::core {

struct PoseSetOptions {
  /// k: poses per set, 2..6 (2 with all pairs as candidates would be the paper's label space).
  int setSize = 3;
  /// Poses kept per feature by the ranking fit; candidates are their k-subsets (C(8, 3) = 56, C(8, 4) = 70).
  int candidatePoses = 8;
  /// Weight domain of the sets' QPs (Box: each weight in [0, 1]; Simplex: convex with the neutral).
  WeightDomain domain = WeightDomain::Box;
  /// Ridge of the ranking fit, relative to the mean diagonal of the normalised patch Gram.
  double rankRidge = 1e-3;
  /// Add the previous frame's sets of the feature and of its neighbours to its candidates.
  bool keepPrevious = true;
};

/// One frame's candidates with their costs and weights.
struct SetFrameCosts {
  SetLabelSpace space;
  std::vector<float> unary;    ///< one per candidate
  std::vector<float> weights;  ///< k per candidate
};

class PoseSetSolver {
 public:
  /// The cost model and graph must outlive the solver.
  PoseSetSolver(const PatchCostModel& costs, const FeatureGraph& graph);

  /// Candidates, costs and weights of one frame. `previous` holds the previous frame's mask per feature (or empty).
  SetFrameCosts frameCosts(const FrameProjection& frame, const std::vector<uint64_t>& previous,
                           const PoseSetOptions& options) const;
  /// Labels and weights from the costs: BP when ks > 0, else each feature's cheapest candidate.
  PoseSetWeights solve(const SetFrameCosts& costs, const std::vector<uint64_t>& previous, double ks, double kt,
                       const BpOptions& bp, BpFrameStats* stats = nullptr, double* energy = nullptr,
                       SolveVisitor* visitor = nullptr, int frameIndex = 0) const;

 private:
  const PatchCostModel& costs_;
  const FeatureGraph& graph_;
};

}  // namespace blendmap::core
