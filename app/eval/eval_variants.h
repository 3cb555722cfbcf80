#pragma once
// The variants `blendmap eval` runs by default (every one the research tried, so the tables show failures too), and
// a file format to give others: one variant per line, `family ; name ; sweep value ; retarget options`, `#` comments.

#include <string>
#include <vector>

#include "app/eval/eval_runner.h"

namespace blendmap::app {

/// The default list: baseline, the paper's BP and its sweep over k = k_s = k_t, the global solve and its lambda_t
/// sweep, and the local variants.
std::vector<EvalVariant> defaultVariants();
/// Reads a variants file (errors name the file and line).
std::vector<EvalVariant> readVariants(const std::string& path);

}  // namespace blendmap::app
