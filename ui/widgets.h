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

/// How plotFrames draws.
struct PlotStyle {
  bool fixedUnit = false;    ///< y from 0 to 1 (weights at their full range); else fitted to the data (fitRange)
  bool includeZero = true;   ///< a fitted range keeps 0 in view
  bool ruler = false;        ///< a frame ruler (ticks and frame indices) along the bottom
  std::vector<char> dashed;  ///< per series: drawn dashed (truth, the baseline overlaid)
};

/// Multi-series plot over frames on the frame ruler (FrameAxis over the full width, as the timeline strip and the
/// frame slider), with y ticks and grid lines, the current frame marked; click or drag to scrub (the frame under the
/// mouse goes to `scrubTo`). Returns true on scrub.
bool plotFrames(const char* id, const std::vector<const std::vector<float>*>& series, const std::vector<Rgb>& colors,
                int numFrames, int frame, float height, const std::string& label, int& scrubTo,
                const PlotStyle& style = {});

/// The frame slider: a track as wide as the region with its grab centred on the frame's playhead (FrameAxis, the
/// same as the strip's and the plots'), "frame N" on it. Click or drag to scrub; true when `frame` changed.
bool frameSlider(const char* id, int numFrames, int& frame, float height);

/// The solve-state strip: one cell per frame (grey stale, light green preview, amber in progress, green solved),
/// orange ticks at label pops, a white line at the current frame. Drag to scrub.
bool timelineStrip(const TimelineModel& tl, int frame, float height, int& scrubTo);

/// A continuous colouring's bar with its title and end values, `width` pixels wide (nothing when hidden).
void colorBarWidget(const ColorBar& bar, float width);

}  // namespace blendmap::ui
