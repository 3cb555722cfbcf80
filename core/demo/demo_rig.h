#pragma once
// The embedded demo rig and demo performance: a procedural face that ships inside the binary, so the CLI, the studio
// and the tests have a rig and a take to work on without any downloaded data.
//
// The rig is built from scratch by deterministic code (no random numbers, no files): a head surface found by casting
// rays from a point inside the skull onto a smooth implicit head (cranium, jaw, cheeks, nose, brow ridge, eye sockets),
// with slits cut into the surface grid for the mouth and the two eye openings, lips and eyelid margins added on top,
// plus eyeballs, two rows of teeth and an open mouth bag as separate mesh components. Expression poses are local
// displacement fields with smooth compact falloffs, named like ICT-FaceKit / ARKit blendshapes so that a Live Link
// Face CSV can drive the rig by name.
//
// Units and axes follow ICT-FaceKit: centimetres, +Y up, +Z towards the viewer (the nose tip has the largest z), the
// head centred near the origin and about 17 cm wide. "_L" poses act on the character's left, which is +x.

#include <Eigen/Core>

#include "core/formats/rig.h"

namespace blendmap::core {

/// Knobs for makeDemoRig. The defaults give 4,906 vertices (4,285 skin, 2 x 162 eyeball, 2 x 68 teeth, 161 mouth bag)
/// and 45 poses; every combination of values is deterministic (the same options always give a bit-identical rig).
struct DemoRigOptions {
  /// Vertices around the head on each ring of the skin grid. Rounded up to an even number (the grid needs a column
  /// on the mid-sagittal plane at the front and at the back) and clamped to at least 48 so the eyes and the mouth
  /// keep enough columns to be cut.
  int skinColumns = 76;
  /// Rings of the skin grid from the bottom of the neck to the crown (the two poles come on top). Clamped to at least
  /// 40. Columns and rings are spaced densely over the face and sparsely over the back of the head.
  int skinRings = 56;
  /// Rings of each eyeball sphere between its two poles (the front pole is the pupil). At least 6.
  int eyeRings = 10;
  /// Segments around each eyeball ring; rounded up to an even number for mirror symmetry, at least 8.
  int eyeSegments = 16;
  /// Adds the teeth rows and the mouth bag, so that an open mouth shows a mouth rather than the inside of the back of
  /// the head. Turn off for a skin-and-eyes-only rig.
  bool mouthInterior = true;
  /// Adds the eyeballs (closed spheres behind the eyelids). Turn off for a skin-only rig with open eye holes.
  bool eyeballs = true;
  /// Uniform scale applied to positions and displacements: 1 keeps centimetres; 0.01 gives metres.
  double scale = 1.0;
  /// Multiplies every pose's displacement; 1 gives the plausible full-strength expressions described in
  /// demo_rig.cpp (a smile moves the mouth corners about 1 cm, jawOpen turns the jaw 15 degrees).
  double poseStrength = 1.0;
};

/// Builds the demo rig: neutral (#V by 3, centimetres times options.scale), the pose deltas (each #V by 3), and quad
/// faces (with triangle fans at the two poles of each sphere-like part). rig.source is "demo" and rig.neutralName is
/// "neutral", so saveRig writes neutral.obj. Poses come in this order: the 16 left/right pairs (browDown, browInnerUp,
/// browOuterUp, eyeBlink, eyeWide, eyeSquint, cheekPuff, cheekSquint, noseSneer, mouthSmile, mouthFrown,
/// mouthStretch, mouthDimple, mouthUpperUp, mouthLowerDown, mouthPress, each _L then _R), then jawOpen, jawLeft,
/// jawRight, jawForward, mouthClose, mouthPucker, mouthFunnel, mouthLeft, mouthRight, mouthRollLower, mouthRollUpper,
/// mouthShrugLower, mouthShrugUpper. Every _R pose (and jawRight, mouthRight) is the exact mirror image (x -> -x) of
/// its left twin, and the neutral is exactly mirror-symmetric.
///
/// At full weight: jawOpen turns the jaw 15 degrees about an axis near the ears (lower lip down ~1.7 cm, chin ~3 cm,
/// upper lip still); mouthSmile pulls the corner ~1 cm up, back and out; eyeBlink brings the upper lid down over the
/// eyeball onto the lower one (~0.75 cm); brows move 0.4-0.65 cm. mouthClose follows ARKit ("closure of the lips
/// independent of jaw position"): at the same weight as jawOpen it exactly cancels the lip gap, so on its own it
/// pushes the lower lip up into the upper one and is meant to be driven together with jawOpen.
Rig makeDemoRig(const DemoRigOptions& options = {});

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
