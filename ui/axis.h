#pragma once
// Plot axes without ImGui: a value range fitted to the data and "nice" tick values (1, 2 or 5 times a power of ten)
// over it, and the frame ruler's mapping from frames to pixels that the timeline strip, the plots, the frame slider
// and the curves share, so their playheads line up.

#include <string>
#include <vector>

namespace blendmap::ui {

struct AxisRange {
  double lo = 0.0, hi = 1.0;
};

/// The range of the finite values of `series`, widened to nice tick values (niceTicks' step) so the data never
/// touches the frame; `includeZero` keeps 0 in it (weights, counts). A flat or empty series gets a unit-wide range.
AxisRange fitRange(const std::vector<const std::vector<float>*>& series, bool includeZero = false, int maxTicks = 5);

/// Tick values covering [lo, hi] at a step of 1, 2 or 5 times a power of ten, at most `maxTicks` + 1 of them, all
/// inside [lo, hi] (up to rounding). Empty when hi <= lo or either end is not finite.
std::vector<double> niceTicks(double lo, double hi, int maxTicks = 5);

/// The step niceTicks uses for [lo, hi].
double niceStep(double lo, double hi, int maxTicks = 5);

/// A tick's label: as few digits as the step needs ("0.25", "120", "1e-03").
std::string tickLabel(double value, double step);

/// The frame ruler: frame f occupies [x0 + width f / n, x0 + width (f + 1) / n); its playhead is the cell's centre.
struct FrameAxis {
  float x0 = 0.0f, width = 1.0f;
  int numFrames = 0;
  float x(double frame) const {
    return numFrames > 0 ? x0 + width * static_cast<float>((frame + 0.5) / numFrames) : x0;
  }
  /// The frame under pixel column `px`, clamped to the take.
  int frameAt(float px) const;
};

}  // namespace blendmap::ui
