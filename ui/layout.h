#pragma once
// Where everything goes in the studio's window: the menu bar at the top; Parameters, View, Marker map and Inspector
// in a column on the left; the pose-set legend on the right; the timeline (left 60%) and the curves at the bottom;
// the 3-D viewports fill the middle, one or two side by side (the compare view), each under its metrics strip (so
// the metrics never cover the face). Side and bottom panels keep their
// pixel sizes until the window is small, then shrink to a share of it. Pure arithmetic, no ImGui.

#include <vector>

#include "render/renderer.h"

namespace blendmap::ui {

/// Layout constants (pixels).
struct LayoutOptions {
  float leftWidth = 330.0f;     ///< Parameters, View, Inspector
  float rightWidth = 300.0f;    ///< legend
  float bottomHeight = 250.0f;  ///< timeline and curves
  float metricsStrip = 0.0f;    ///< height of the metrics strip above each viewport (0: none)
};

/// The panels' and viewports' places in a window, pixels from its top-left corner.
struct StudioLayout {
  float top = 0;            ///< below the menu bar
  float left = 0;           ///< width of the left column
  float right = 0;          ///< width of the legend
  float bottom = 0;         ///< height of the timeline and curves
  float middleHeight = 0;   ///< height of the columns and viewports between the menu bar and the bottom panels
  float timelineWidth = 0;  ///< the curves take the rest of the bottom
  render::ViewRect area;    ///< the whole viewport area, strips included
  std::vector<render::ViewRect> views;   ///< 1 viewport, or 2 side by side with a 2-pixel gap, below their strips
  std::vector<render::ViewRect> strips;  ///< each viewport's metrics strip, above it (height 0 without strips)
};

/// The layout of a `width` by `height` window whose menu bar is `menuHeight` high, showing `numViews` viewports.
StudioLayout computeLayout(int width, int height, float menuHeight, int numViews, const LayoutOptions& options = {});

}  // namespace blendmap::ui
