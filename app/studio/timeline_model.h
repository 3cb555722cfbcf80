#pragma once
// The Timeline panel's model and the take-wide metrics of the metrics overlay, from the scheduler's frames: each
// frame's solve state, per-frame energy, label flips and marker RMS of the shown solver, the frames where the pose
// sets "pop" (many features change set at once, N jumps to them), and the metrics of method.md over the frames
// solved so far. Plain functions of the frames, so they are tested without a window.

#include <vector>

#include "app/studio/document.h"
#include "app/studio/solve_scheduler.h"
#include "ui/studio_model.h"

namespace blendmap::studio {

/// The background solve's state: the progress bar, its text and the time left.
void fillTimelineProgress(const SchedulerProgress& progress, ui::TimelineModel& timeline);

/// Status (of `primary`, the BP solve) and plots (of `shown`, the solver the viewport shows) per frame; with
/// `overlay` (the baseline, in the compare view) its flips too, for the flips plot to overlay. Returns the frames
/// where at least 5% of the features changed pose set since the previous frame (also put in timeline.pops).
std::vector<int> fillTimelineFrames(const Document& doc, const std::vector<SolvedFrame>& primary,
                                    const std::vector<SolvedFrame>& shown, ui::TimelineModel& timeline,
                                    const std::vector<SolvedFrame>* overlay = nullptr);

/// Take metrics over frames 0.. while they are solved: label flips, edge discontinuity and poses per frame (core
/// metrics), marker RMS and, with a truth cache, dense RMS against doing nothing. `baseline` counts every solved
/// frame as done (the baseline is never stale).
ui::TakeMetricsModel takeMetrics(const Document& doc, const std::vector<SolvedFrame>& frames, bool baseline);

}  // namespace blendmap::studio
