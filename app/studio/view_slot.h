#pragma once
// One viewport's content, kept between UI frames: the blended mesh with its colours, the target and reconstructed
// markers, the error vectors, the legend's visible vertices and the map-mode overlay. Each part remembers what it
// was built from (document, frame, the scheduler's revision of that frame, the colouring, the camera) and is rebuilt
// only when that changed, so an idle studio does no work per frame and a slider drag rebuilds only the colours or
// only the shown frame. The compare view has two slots (BP left, the independent baseline right) sharing one camera.

#include <cstdint>
#include <vector>

#include "app/palette/palette.h"
#include "app/studio/document.h"
#include "app/studio/solve_scheduler.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "ui/studio_model.h"
#include "ui/ui_state.h"

namespace blendmap::studio {

/// One viewport's geometry, kept between frames; rebuilt only when what it shows changed.
struct ViewSlot {
  bool baseline = false;  ///< shows the independent baseline
  render::MeshData mesh;
  render::PointLayer targets, reconstructed;
  render::LineLayer errors;
  render::Points3f markerPositions;  ///< target markers (#M by 3, NaN missing), for picking
  std::vector<int> targetMarkers;    ///< the take marker of each row of `targets` (the present ones)
  bool hasSolution = false;
  // What the geometry and colours were built from.
  const Document* builtDoc = nullptr;
  int builtFrame = -1;
  uint64_t builtRevision = 0;
  uint64_t builtColoring = 0;
  SolvedFrame current;            ///< the shown frame's solution and statistics
  std::vector<uint64_t> setKeys;  ///< the pose sets `current` shows on the face (setsOnFace)
  core::FrameSolution previous;   ///< frame - 1 (for label changes)
  ui::ColorBar bar;
  ui::ColorKey key;
  bool categorical = false;
  // Map mode overlay: the selected marker and the last correction (old vertex -> new vertex).
  // The legend counts over the face vertices visible in this viewport (visibility.h).
  std::vector<char> visible;  ///< per vertex, as last computed
  uint64_t builtLegendKey = 0;
  double visibilityMs = 0.0;     ///< what the last visibility pass took
  render::PointLayer mapHalo;    ///< a large yellow disc under the selected marker
  render::PointLayer mapPoints;  ///< old vertex (red), new vertex (green), the selected marker's vertex (cyan)
  render::LineLayer mapLines;
  uint64_t builtMapKey = 0;
};

/// A freshly opened document: the neutral mesh in plain grey, no markers, nothing solved; every cache stale.
void resetSlot(ViewSlot& slot, const Document& doc);

/// The key of the face colouring `view` asks for (kind, pose, error scale).
uint64_t coloringKey(const ui::ViewState& view);

/// Rebuilds the mesh positions, markers and error vectors for `frame` when the document, the frame or the
/// scheduler's revision of it changed (the colours then follow, see updateSlotColors). True when it rebuilt.
bool updateSlotGeometry(ViewSlot& slot, const Document& doc, const SolveScheduler& scheduler, int frame);

/// The shown frame's metrics (the metrics overlay), from the slot's current solution.
ui::FrameMetrics slotFrameMetrics(const ViewSlot& slot);

/// Recolours the face and the error vectors when the colouring or the geometry changed. Pose-set colours come from
/// (and are added to) `palette`. True when it recoloured.
bool updateSlotColors(ViewSlot& slot, const Document& doc, const ui::ViewState& view, int frame,
                      const palette::PoseSetColors& palette);

/// Gives the target and reconstructed markers rims that stand out on the face colour at their marker's vertex
/// (palette::contrastOutline): dark on light sets, light on dark ones.
void setMarkerOutlines(ViewSlot& slot, const Document& doc);

/// Recounts the legend over the face vertices visible in `rect` through `camera` when the solution, the colours, the
/// viewport's size or the camera changed.
void updateSlotLegend(ViewSlot& slot, const Document& doc, const render::OrbitCamera& camera,
                      const render::ViewRect& rect, const palette::PoseSetColors& palette, ui::SolverView& out);

/// What the renderer draws for the slot: the layers `view` has on, and the map overlay in the map mode.
render::ViewContent slotContent(ViewSlot& slot, const ui::ViewState& view);
render::DrawStyle slotStyle(const ViewSlot& slot, const ui::ViewState& view);

}  // namespace blendmap::studio
