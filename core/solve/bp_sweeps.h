#pragma once
// The sweep schedule of min-sum loopy BP (method.md, "Solver"), shared by BpSolver (pose pairs) and SetBpSolver
// (pose sets): up to BpOptions::maxSweeps forward+backward sweeps over the features, each reported to the visitor
// (which may cancel), stopping once no message changed by more than BpOptions::tolerance.

#include <algorithm>

#include "core/solve/bp_solver.h"
#include "core/solve/visitor.h"
#include "core/util/error.h"

namespace blendmap::core {

/// `halfSweep(forward)` sends every feature's messages in feature order (forward) or in reverse, and returns the
/// largest change of any message it sent. Fills stats.sweeps, stats.change and stats.converged; throws Cancelled
/// when the visitor asks to stop.
template <class HalfSweep>
void runBpSweeps(const BpOptions& options, int frameIndex, SolveVisitor* visitor, BpFrameStats& stats,
                 HalfSweep&& halfSweep) {
  for (int s = 0; s < options.maxSweeps; ++s) {
    double change = halfSweep(true);
    change = std::max(change, halfSweep(false));
    stats.sweeps = s + 1;
    stats.change = change;
    if (visitor && !visitor->sweep(frameIndex, s, change)) throw Cancelled();
    if (change < options.tolerance) {
      stats.converged = true;
      return;
    }
  }
}

}  // namespace blendmap::core
