#pragma once
// The Inspector panel follows the mouse: what is under pixel (x, y) of a viewport (a marker's disc within seven
// pixels, else the face vertex the ray hits first, picking.h) and the numbers of the feature that owns it
// (inspector.h), for the solution that viewport shows.

#include "app/studio/document.h"
#include "app/studio/view_slot.h"
#include "core/retarget/retargeter.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "ui/studio_model.h"

namespace blendmap::studio {

/// Fills `inspector` for pixel (x, y) of viewport `rect` showing `slot` through `camera`; `params` are those the
/// slot's solution was solved with. When the pixel shows nothing solved, `inspector` is only marked invalid.
void inspectAt(Document& doc, const ViewSlot& slot, const render::OrbitCamera& camera, const render::ViewRect& rect,
               float x, float y, const core::SolveParams& params, ui::InspectorModel& inspector);

}  // namespace blendmap::studio
