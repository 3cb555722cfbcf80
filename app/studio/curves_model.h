#pragma once
// The Curves panel's model: weight curves over the take. With a feature selected (clicked in the viewport), the
// weights its pose sets give their poses frame by frame (up to eight poses, largest peak first); with a pose
// selected, that pose's mean weight over the face for BP and for the baseline; otherwise the mean weights of the six
// poses that peak highest under the shown solver. Unsolved frames are NaN, so the plot shows gaps where the solve has
// not reached.

#include <string>
#include <vector>

#include "app/studio/document.h"
#include "app/studio/solve_scheduler.h"
#include "ui/studio_model.h"
#include "ui/ui_state.h"

namespace blendmap::studio {

/// The curves for `view`'s selection (selectedFeature, selectedPose) and mode: the curves follow the shown solver
/// (the baseline in the baseline view, else the primary solve, named `primaryName`, e.g. "BP"), and the title says
/// which. `featureNames` names each feature (its marker); `primary` and `baseline` are every frame of the two
/// solves. With truth curves (Document::truthCurves) each pose's truth follows its curve, flagged `truth`.
ui::CurvesModel curvesModel(const Document& doc, const ui::ViewState& view,
                            const std::vector<std::string>& featureNames, const std::vector<SolvedFrame>& primary,
                            const std::vector<SolvedFrame>& baseline, const std::string& primaryName = "BP");

}  // namespace blendmap::studio
