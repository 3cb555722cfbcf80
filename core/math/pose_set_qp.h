#pragma once
// The exact QP of a pose set of up to six poses: the generalisation of pose_pair_qp.h behind larger pose sets.
//
//   minimise  f(w) = c - 2 b^T w + w^T G w  =  |rho - sum_q w_q d_q|^2     over k <= kMaxSetSize weights
//   over      Box:     0 <= w_q <= 1 each                    (our variant), or
//             Simplex: w_q >= 0 and sum_q w_q <= 1           (the paper's convex combination with the neutral)
//
// G (k by k) is the set's block of the patch Gram, b its block of the projection, c = |rho|^2. f is convex, so the
// minimum is the feasible stationary point of one face of the region (variables fixed at 0, at 1, or, for Simplex,
// on the plane sum = 1); all faces are enumerated (3^k for Box, 2^(k+1) for Simplex; k = 4: 81 or 32 tiny solves,
// k = 6: 729 or 128)
// and the best feasible one is kept. Faces whose reduced system is singular are skipped: a line of minimisers then
// meets the region's boundary, a lower face that is enumerated too. k = 2 agrees with fitPosePair.

#include "core/math/pose_pair_qp.h"

namespace blendmap::core {

constexpr int kMaxSetSize = 6;

struct SetFit {
  double cost = 0.0;           ///< the minimum of f (clamped at 0 against rounding)
  double w[kMaxSetSize] = {};  ///< the minimising weights
};

/// `G` is k by k row-major (G[q * k + r]), `b` has k entries. 1 <= k <= kMaxSetSize.
SetFit fitPoseSet(int k, const double* G, const double* b, double c, WeightDomain domain);

}  // namespace blendmap::core
