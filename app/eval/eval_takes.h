#pragma once
// The takes `blendmap eval` covers: ICT-FaceKit driven by the Live Link recording (synthetic markers with ground
// truth, method.md's setting) and AnimFace's real optical takes on ICT-FaceKit through a marker map (no truth:
// held-out markers).

#include <string>

#include "app/eval/eval_runner.h"

namespace blendmap::app {

/// method.md's setting: 100 markers farthest-point sampled on the face (0-9408), 0.3 mm noise, 1% occlusion, head
/// motion, a millimetre take, seed 1, 30 neutral lead-in frames. `holdout` > 0 adds --holdout to every variant.
EvalTake ictLiveLinkTake(const core::Rig& rig, const std::string& liveLinkCsv, int holdout = 0);

/// An AnimFace Maya ASCII take on the rig through `mapPath` with retarget's defaults (they choose displacement
/// transfer from the take's neutral and the take's rigid cluster as stable markers), every `holdout`-th marker
/// hidden, every `stride`-th frame kept (1 = all).
EvalTake animFaceTake(const core::Rig& rig, const std::string& name, const std::string& title,
                      const std::string& maPath, const std::string& mapPath, int holdout, int stride);

/// Any take file (markers named v<index> or a map), with an optional truth PC2; `baseOptions` as in EvalTake.
EvalTake fileTake(const core::Rig& rig, const std::string& takePath, const std::string& mapPath,
                  const std::string& truthPath, const std::string& baseOptions, const std::string& name = "take",
                  const std::string& title = "");

}  // namespace blendmap::app
