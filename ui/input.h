#pragma once
// Keyboard shortcuts and the viewports' mouse. Keys step and play the take, switch views and colourings, move the
// camera and drive the map mode; they are ignored while a text field has focus. The mouse orbits (left drag), pans
// (right or middle drag, or Shift+left) and zooms (wheel) the shared camera, reports hovering to the app (the
// inspector), and a click that did not move selects the hovered feature's curves or, in the map mode, a marker and
// then the vertex it belongs on. It acts only over a viewport that no panel covers; a drag that started in a viewport
// keeps going over the panels.

#include <vector>

#include "render/renderer.h"
#include "ui/studio_ui.h"

namespace blendmap::ui {

void handleKeys(StudioUi& ui);
/// `rects`: the viewports as laid out this frame.
void handleViewportMouse(StudioUi& ui, const std::vector<render::ViewRect>& rects);

}  // namespace blendmap::ui
