#pragma once
// What a viewport shows, as JSON: the file `--screenshot out.png` writes beside the picture (out.png.json) and the
// tests read. For each viewport: its solver and rectangle in the window, the target markers' pixels (so a test can
// look for them in the PNG), the legend's colours and coverage, the metrics overlay's numbers and, in the map mode,
// the pixels of the selected marker and of the last correction's old and new vertex. Pixels are window pixels,
// origin top left.

#include <string>

#include "app/studio/document.h"
#include "app/studio/map_editor.h"
#include "app/studio/view_slot.h"
#include "core/util/json.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "ui/studio_model.h"

namespace blendmap::studio {

/// Viewport `slot` laid out at `rect`, seen through `camera`; `sv` is its solver's model, `solver` its name.
core::Json describeView(const ViewSlot& slot, const render::ViewRect& rect, const render::OrbitCamera& camera,
                        const ui::SolverView& sv, const std::string& solver);

/// The map overlay of that viewport: `selectedMarker` (-1: none) and the correction `shown`.
core::Json describeMapOverlay(const ViewSlot& slot, const render::ViewRect& rect, const render::OrbitCamera& camera,
                              const Document& doc, int selectedMarker, const MapEdit& shown);

}  // namespace blendmap::studio
