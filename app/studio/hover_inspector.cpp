#include "app/studio/hover_inspector.h"

#include <algorithm>
#include <string>

#include "app/studio/inspector.h"
#include "app/studio/picking.h"

namespace blendmap::studio {

void inspectAt(Document& doc, const ViewSlot& slot, const render::OrbitCamera& camera, const render::ViewRect& rect,
               float x, float y, const core::SolveParams& params, ui::InspectorModel& inspector) {
  if (!slot.hasSolution) {
    inspector.valid = false;
    return;
  }
  const core::Retargeter& r = *doc.retargeter;
  int feature = -1;
  std::string what;
  const int marker = pickMarker(slot.markerPositions, camera, rect.width, rect.height, x, y, 7.0f);
  if (marker >= 0) {
    what = "marker " + doc.take.markerNames[marker];
    const auto& fm = r.featureMarkers();
    auto it = std::find(fm.begin(), fm.end(), marker);
    if (it != fm.end())
      feature = static_cast<int>(it - fm.begin());
    else
      what += " (held out: not a feature)";
  } else {
    const render::Ray ray = camera.ray(x, y, rect.width, rect.height);
    const MeshHit hit = pickMesh(slot.mesh.positions, doc.triangles, ray);
    if (!hit.hit) {
      inspector.valid = false;
      return;
    }
    what = "vertex " + std::to_string(hit.vertex);
    feature = doc.owner[hit.vertex];
  }
  core::SolveParams p = params;
  if (slot.baseline) p.solver = core::SolverKind::Independent;
  inspector = inspectFeature(doc, slot.builtFrame, slot.current.solution,
                             slot.previous.solved() ? &slot.previous : nullptr, p, feature, &slot.current.stats);
  inspector.what = what;
  inspector.solver = slot.baseline ? "independent" : core::solverName(params.solver);
  if (feature < 0) inspector.valid = marker >= 0;
}

}  // namespace blendmap::studio
