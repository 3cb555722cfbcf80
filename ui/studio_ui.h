#pragma once
// The studio's window, immediate mode (Dear ImGui): drawStudioUi lays the panels out (layout.h), draws each of them
// (panels.h, one file per panel, sharing widgets.h) and handles the keyboard and the viewports' mouse (input.h).
// Panels edit the plain state they are given and call ui::Actions when a widget reports a change; they compute
// nothing themselves. It returns where the 3-D viewports go, which the window then draws.

#include <vector>

#include "core/retarget/retargeter.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "ui/actions.h"
#include "ui/file_browser.h"
#include "ui/layout.h"
#include "ui/studio_model.h"
#include "ui/ui_state.h"

namespace blendmap::ui {

/// Everything the panels read and edit for one frame.
struct StudioUi {
  const StudioModel* model = nullptr;
  ViewState* view = nullptr;
  PlaybackState* playback = nullptr;
  core::SolveParams* params = nullptr;  ///< the parameters being edited (the app's copy is applied on change)
  render::OrbitCamera* camera = nullptr;
  FileBrowserState* browser = nullptr;
  Actions* actions = nullptr;
  int numViews = 1;
  bool interactive = true;                     ///< false for headless screenshots: no mouse or keyboard handling
  std::vector<render::ViewRect> metricsRects;  ///< written by drawStudioUi: each viewport's metrics strip (window px)
};

/// Draws the whole UI for a window of `width` by `height` pixels and handles the keyboard and the viewports' mouse.
/// Returns the viewport rectangles (1, or 2 side by side in the compare view).
std::vector<render::ViewRect> drawStudioUi(StudioUi& ui, int width, int height, const LayoutOptions& layout = {});

/// The keyboard and mouse help text (also printed by `blendmap-studio --help`).
const char* keyboardHelp();

}  // namespace blendmap::ui
