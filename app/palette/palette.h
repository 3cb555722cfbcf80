#pragma once
// The colours of the studio and of the `blendmap eval` figures, in one place (no GL, no ImGui, no core: a layer of
// its own that app/studio and app/eval both link).
//
// Continuous values use viridis (perceptually uniform, readable in grey) for weights and a green-yellow-red ramp
// for errors. Categories come in two kinds:
//  - pose sets on a face (the studio's colouring, its legend and its curves): categorical(k) is an endless
//    sequence of golden-angle hues with alternating saturation and value, none of them white or grey (which the
//    markers and unused skin use); PoseSetPalette gives each pose set the next one the first time it is seen and
//    keeps it, so a set keeps its colour from frame to frame and is the same colour in both halves of the compare
//    view. hashColor(key) instead derives a colour from the set itself (eval's figures, where equal sets across
//    solvers must look equal without shared state).
//  - lines of a plot (eval's figures): lineColor(i), sixteen high-contrast colours (Tableau 10 first), cycling.
// Float colours are linear RGB in [0, 1], the same type as ui::Rgb; 8-bit colours are for the PNG rasters.

#include <array>
#include <cstdint>
#include <unordered_map>

namespace blendmap::palette {

/// Linear RGB in [0, 1] (what OpenGL and ImGui take).
using Color = std::array<float, 3>;

/// 8-bit RGB (what the eval figures' rasters take).
struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
};

/// Viridis at t in [0, 1] (clamped; NaN as 0).
Color viridis(float t);
/// Errors: green (0) through yellow to red (1), clamped.
Color errorRamp(float t);
/// The skin grey of vertices no colouring applies to.
Color skinColor();

/// The k-th colour of the pose-set sequence (k >= 0).
Color categorical(int k);
/// A colour for any 64-bit key: a hue from its hash, saturation 0.55-0.85, value 0.75-0.95.
Rgb8 hashColor(uint64_t key);
/// The i-th line of a plot (cycling, negative i too).
Rgb8 lineColor(int i);

/// Stable pose-set colours: each label gets the next categorical() colour on first use and keeps it.
class PoseSetPalette {
 public:
  /// The colour of a pose set (label index); assigns the next sequence colour on first use.
  Color color(int label);
  int assigned() const { return static_cast<int>(index_.size()); }
  void clear() { index_.clear(); }

 private:
  std::unordered_map<int, int> index_;
};

}  // namespace blendmap::palette
