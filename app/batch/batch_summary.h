#pragma once
// The summary of `blendmap batch`: one row per take (status, frames, solver, metrics, time, error), written as
// summary.csv and summary.md into --out, atomically, sorted by name. A shard of a job array writes its rows to
// `<out>/.batch/shard-<I>-of-<N>.json` instead; `batch --merge` reads every shard's rows and writes the summary.

#include <string>
#include <vector>

#include "core/util/json.h"

namespace blendmap::app {

struct BatchRow {
  std::string name;    ///< output folder under --out
  std::string take;    ///< take file
  std::string status;  ///< "done" (solved now), "skipped" (up to date), "failed"
  std::string error;   ///< why it failed (empty otherwise)
  /// What the summary needs of the take's report.json (reportSummary: frames, solver, metrics, timings); null when
  /// it failed.
  core::Json report;
  double seconds = 0.0;  ///< wall time of this run for the take (0 when skipped)
};

/// The members of a report.json the summary shows (frames, solver, metrics, timings, batch), without its per-frame
/// series, so that thousands of rows stay small in memory and in the shards' files.
core::Json reportSummary(const core::Json& report);

/// summary.csv: name,status,frames,solver,marker_rms,heldout_marker_rms,label_flips,poses_per_frame,retarget_seconds,
/// seconds,take,error (numbers from report.json; retarget_seconds is its timings.total_ms: the retarget that made the
/// outputs, also for a skipped take).
std::string summaryCsv(std::vector<BatchRow> rows);
/// summary.md: the counts, then the same columns as a table.
std::string summaryMarkdown(std::vector<BatchRow> rows);
/// Writes both into `outDir`, atomically each.
void writeSummary(const std::string& outDir, const std::vector<BatchRow>& rows);

/// A shard's rows as JSON, and back (throws core::Error naming `source`).
core::Json rowsJson(const std::vector<BatchRow>& rows);
std::vector<BatchRow> rowsFromJson(const core::Json& j, const std::string& source);

/// `<out>/.batch/shard-<index>-of-<count>.json`.
std::string shardFile(const std::string& outDir, int index, int count);
/// Reads every shard's rows from `outDir` (all N shards of one N must be there); throws core::Error naming the
/// missing shards or a take two shards both claim.
std::vector<BatchRow> mergeShards(const std::string& outDir);

}  // namespace blendmap::app
