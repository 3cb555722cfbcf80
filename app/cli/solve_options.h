#pragma once
// The solver, cost, graph, blending and alignment options shared by `retarget` and `demo`, declared once.

#include "app/cli/args.h"
#include "core/pipeline/pipeline.h"

namespace blendmap::app {

/// Declares --solver, --ks, --kt, --max-sweeps, ... on `args`.
void declareSolveOptions(Args& args);
/// Applies --preset (if given) and reads the options into the job's setup and params (validating ranges).
void readSolveOptions(Args& args, core::RetargetJob& job);

}  // namespace blendmap::app
