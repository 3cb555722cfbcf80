#pragma once
// The inspector's numbers for one feature: its pose set and weights, and the best alternative pose sets with their
// costs. The data cost is the feature's R_i(t) (normalised units, from the cached unaries); the local cost adds
// the temporal term against the previous frame's set and the spatial terms against the neighbours' current sets,
// i.e. what the energy would charge for switching this one feature alone.

#include "app/studio/document.h"
#include "app/studio/solve_scheduler.h"
#include "ui/studio_model.h"

namespace blendmap::studio {

struct InspectOptions {
  /// How many alternatives besides the chosen set.
  int alternatives = 5;
};

ui::InspectorModel inspectFeature(Document& doc, int frame, const core::FrameSolution& solution,
                                  const core::FrameSolution* previous, const core::SolveParams& params, int feature,
                                  const FrameStats* stats, const InspectOptions& options = {});

}  // namespace blendmap::studio
