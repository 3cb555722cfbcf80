#pragma once
// Markdown tables and a raw CSV of eval runs.

#include <string>
#include <vector>

#include "app/eval/eval_runner.h"

namespace blendmap::app {

/// A markdown table of the runs on one take (columns chosen by whether the take has truth and held-out markers).
std::string runsTableMarkdown(const EvalTake& take, const std::vector<EvalRun>& runs);
/// Every metric of every run, one row each (for scripts).
std::string runsCsv(const std::vector<EvalRun>& runs);

}  // namespace blendmap::app
