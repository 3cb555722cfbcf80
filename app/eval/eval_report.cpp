#include "app/eval/eval_report.h"

#include <cmath>
#include <cstdio>

#include "core/util/format.h"

namespace blendmap::app {

namespace {
std::string f(const char* fmt, double v) {
  return std::isfinite(v) ? core::fmt(fmt, v) : "—";
}
}  // namespace

std::string runsTableMarkdown(const EvalTake& take, const std::vector<EvalRun>& runs) {
  const bool truth = !take.truth.empty();
  bool heldout = false;
  for (const auto& r : runs) heldout |= std::isfinite(r.metrics.heldoutMarkerRms);
  // The error every row is compared with: the most accurate regularised global solve (family "global"), the
  // baseline a TD would reach for first. Dense RMS with truth, else held-out marker RMS.
  auto errorOf = [&](const EvalRun& r) {
    if (!r.error.empty()) return std::nan("");
    return truth ? r.metrics.denseRms : heldout ? r.metrics.heldoutMarkerRms : std::nan("");
  };
  const EvalRun* global = nullptr;
  for (const auto& r : runs)
    if (r.variant.family == "global" && std::isfinite(errorOf(r)) && (!global || errorOf(r) < errorOf(*global)))
      global = &r;
  std::string out;
  if (global) {
    const double doNothing = truth ? global->metrics.denseRmsDoNothing : global->heldoutDoNothing;
    out += "x global: each row's " + std::string(truth ? "dense RMS" : "held-out marker RMS") + " over that of `" +
           global->variant.name + "`, the most accurate regularised global solve (" + f("%.4f", errorOf(*global)) +
           ", " + f("%.3f", errorOf(*global) / doNothing) + " of doing nothing); below 1 beats it.\n\n";
  }
  out += "| variant | options | label flips | edge disc. | poses/frame | active poses/frame |";
  std::string rule = "|---|---|---|---|---|---|";
  if (truth) out += " dense RMS | dense / do-nothing | jitter ratio |", rule += "---|---|---|";
  if (heldout) out += " held-out marker RMS | held-out / do-nothing |", rule += "---|---|";
  if (global) out += " x global |", rule += "---|";
  out += " marker RMS | solve ms/frame |\n";
  rule += "---|---|\n";
  out += rule;
  for (const auto& r : runs) {
    const auto& m = r.metrics;
    out += "| " + r.variant.name + " | `" + r.variant.options + "` | ";
    if (!r.error.empty()) {
      out += "failed: " + r.error + " |\n";
      continue;
    }
    out += f("%.4f", m.labelFlips) + " | " + f("%.3f", m.edgeDiscontinuity) + " | " + f("%.2f", m.posesPerFrame) +
           " | " + f("%.2f", m.activePosesPerFrame) + " |";
    if (truth)
      out += " " + f("%.4f", m.denseRms) + " | " + f("%.3f", m.denseRms / m.denseRmsDoNothing) + " | " +
             f("%.2f", m.jitterRatio) + " |";
    if (heldout)
      out += " " + f("%.4f", m.heldoutMarkerRms) + " | " + f("%.3f", m.heldoutMarkerRms / r.heldoutDoNothing) + " |";
    if (global) out += " " + f("%.3f", errorOf(r) / errorOf(*global)) + " |";
    out += " " + f("%.4f", m.markerRms) + " | " + f("%.1f", r.solveMsPerFrame) + " |\n";
  }
  return out;
}

std::string runsCsv(const std::vector<EvalRun>& runs) {
  std::string out =
      "take,family,variant,sweep,label_flips,edge_discontinuity,poses_per_frame,active_poses_per_frame,dense_rms,"
      "dense_rms_do_nothing,jitter_ratio,heldout_marker_rms,heldout_do_nothing,marker_rms,solve_ms_per_frame,unary_ms_"
      "per_frame,"
      "options,error\n";
  auto g = [](double v) { return std::isfinite(v) ? f("%.6g", v) : std::string(); };
  for (const auto& r : runs) {
    const auto& m = r.metrics;
    out += r.take + "," + r.variant.family + "," + r.variant.name + "," + g(r.variant.sweep) + "," + g(m.labelFlips) +
           "," + g(m.edgeDiscontinuity) + "," + g(m.posesPerFrame) + "," + g(m.activePosesPerFrame) + "," +
           g(m.denseRms) + "," + g(m.denseRmsDoNothing) + "," + g(m.jitterRatio) + "," + g(m.heldoutMarkerRms) + "," +
           g(r.heldoutDoNothing) + "," + g(m.markerRms) + "," + g(r.solveMsPerFrame) + "," + g(r.unaryMsPerFrame) +
           ",\"" + r.variant.options + "\",\"" + r.error + "\"\n";
  }
  return out;
}

}  // namespace blendmap::app
