#pragma once
// The demo performance: a scripted sequence of facial expressions as blendshape weights, for any rig whose poses carry
// ICT-FaceKit / ARKit names (the demo rig, demo_rig.h, has all of them). The script is a list of events, each a pose
// with a smoothstep attack, a hold and a release; events on one pose combine like independent probabilities, so the
// weights stay in [0, 1] and smooth. The demo scene (demo_scene.h) observes this performance as a marker take.

#include <Eigen/Core>

#include "core/formats/rig.h"

namespace blendmap::core {

/// A procedural facial performance for `rig`: a frames by rig.numPoses() matrix of weights in [0, 1], one row per
/// frame at `fps`. The first `leadIn` rows are all zero (a neutral hold that alignment can use); then comes a scripted
/// 10.5 s sequence: talking-like jaw and lip activity, smiles, brow raises and frowns, blinks every few seconds, a
/// wink, a sneer, puffed cheeks, asymmetric left/right moments, each with smoothstep attack, hold and release and
/// usually 2 to 6 poses active at once, some at partial weight. The default 660 frames at 60 fps play the script once.
/// A longer take loops the script, mirrored left/right on every other pass; a shorter one plays it faster. Poses are
/// matched by name (rig.poseIndex), names the rig lacks are skipped and poses it has that the script never names stay
/// at zero, so any ARKit- or ICT-named rig can be driven. Deterministic. Returns an empty matrix when frames <= 0.
Eigen::MatrixXd makeDemoPerformance(const Rig& rig, int frames = 660, double fps = 60.0, int leadIn = 30);

}  // namespace blendmap::core
