#pragma once
// Small immediate-mode widgets the panels share: colour conversion to ImGui, number formatting, the logarithmic
// parameter slider, the per-frame plot and the solve-state strip (both scrub the frame on click or drag), and the
// colour bar. Each draws at the cursor of the current ImGui window and keeps no state of its own.

#include <imgui.h>

#include <string>
#include <vector>

#include "core/util/format.h"

#include "ui/studio_model.h"

namespace blendmap::ui {

ImU32 rgbU32(const Rgb& c, float alpha = 1.0f);
ImVec4 rgbVec(const Rgb& c);

using core::fmt;  ///< one number through a printf format (core/util/format.h)
/// A duration for people: "850 ms", "12.5 s", "3 min"; "?" when negative (unknown).
std::string duration(double seconds);

/// k_s / k_t: a logarithmic slider (0.001 to 100) and a typed entry beside it that accepts [typedMin, typedMax]
/// (the command line's range, core/retarget/solve_limits.h). True when the value changed.
bool logParameter(const char* label, double* v, double typedMin, double typedMax, const char* help);

/// Multi-series plot over frames with the current frame marked; click or drag to scrub (the frame under the mouse
/// goes to `scrubTo`). `fixedUnit`: the y range is 0..1 instead of the series' range. Returns true on scrub.
bool plotFrames(const char* id, const std::vector<const std::vector<float>*>& series, const std::vector<Rgb>& colors,
                int numFrames, int frame, float height, const std::string& label, int& scrubTo, bool fixedUnit = false);

/// The solve-state strip: one cell per frame (grey stale, light green preview, amber in progress, green solved),
/// orange ticks at label pops, a white line at the current frame. Drag to scrub.
bool timelineStrip(const TimelineModel& tl, int frame, float height, int& scrubTo);

/// A continuous colouring's bar with its title and end values, `width` pixels wide (nothing when hidden).
void colorBarWidget(const ColorBar& bar, float width);

}  // namespace blendmap::ui
