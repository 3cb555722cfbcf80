#pragma once
// The studio's window: GLFW (OpenGL 3.3 core), Dear ImGui's GLFW and OpenGL3 backends, the GlRenderer, and the
// main loop that drives StudioApp. The same loop serves the interactive app, headless screenshots (--screenshot:
// wait until the requested frame is solved and drawn, let ImGui settle for a few frames, read the back buffer before
// swapping, write the PNG and a JSON description beside it, exit) and measurements (--measure).

#include <string>

#include "app/studio/studio_app.h"

namespace blendmap::studio {

struct WindowOptions {
  int width = 1600, height = 900;  ///< window size, pixels
  std::string screenshot;          ///< write this PNG and exit (headless use)
  double timeoutSeconds = 600.0;   ///< give up on a screenshot or measurement after this long
  bool measure = false;            ///< measure frame rate, slider latency and whole-take re-solve time, print JSON
  std::string measureOut;          ///< also write the measurement JSON here
  /// Headless only: the mouse hovers this pixel of the first viewport (from its top-left) every frame, so a
  /// screenshot shows the inspector and its highlight as a user hovering there would see them (-1: no hover).
  float hoverX = -1.0f, hoverY = -1.0f;
  /// Headless only: open this window before the screenshot ("help", "browser"), to look at it.
  std::string showWindow;
};

/// Exit codes of blendmap-studio.
enum ExitCode { kExitOk = 0, kExitLoadFailed = 1, kExitUsage = 2, kExitNoDisplay = 3, kExitRenderFailed = 4 };

/// Runs the window until the user quits (or the screenshot / measurement is done). Returns an ExitCode.
int runStudioWindow(StudioOptions options, const WindowOptions& window);

/// The message printed where no display is available.
const char* noDisplayMessage();

}  // namespace blendmap::studio
