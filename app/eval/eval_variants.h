#pragma once
// The variants `blendmap eval` runs by default (every one the research tried, so the tables show failures too), and
// a file format to give others: one variant per line, `family ; name ; sweep value ; retarget options`, `#` comments.

#include <string>
#include <vector>

#include "app/eval/eval_runner.h"

namespace blendmap::app {

/// The default list: the baseline, the paper's BP and its sweep over k = k_s = k_t, every local variant the research
/// tried (those that failed too), and the global solve with its lambda_t sweep, cross-validated L1 / L2 (family
/// "global", the default) and plain (family "global reg off"). Variants are named "<family> k=<k>" ("lt=" for the
/// global ones).
std::vector<EvalVariant> defaultVariants();
/// Reads a variants file (errors name the file and line).
std::vector<EvalVariant> readVariants(const std::string& path);

}  // namespace blendmap::app
