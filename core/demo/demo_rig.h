#pragma once
// The embedded demo rig: a procedural face that ships inside the binary, so the CLI, the studio and the tests have a
// rig to work on without any downloaded data (demo_performance.h drives it, demo_scene.h films it as a marker take).
//
// The rig is built from scratch by deterministic code (no random numbers, no files) in three steps, one file each:
// head_sdf.h, a smooth implicit head (cranium, jaw, cheeks, nose, brow ridge, eye sockets); head_mesher.h, a surface
// found by casting rays onto it from a point inside the skull, with slits cut into the surface grid for the mouth and
// the two eye openings, lips and eyelid margins added on top, plus eyeballs, two rows of teeth and an open mouth bag
// as separate mesh components; demo_poses.h, expression poses as local displacement fields with smooth compact
// falloffs, named like ICT-FaceKit / ARKit blendshapes so that a Live Link Face CSV can drive the rig by name.
//
// Units and axes follow ICT-FaceKit: centimetres, +Y up, +Z towards the viewer (the nose tip has the largest z), the
// head centred near the origin and about 17 cm wide. "_L" poses act on the character's left, which is +x.

#include "core/demo/head_mesher.h"
#include "core/formats/rig.h"

namespace blendmap::core {

/// Knobs for makeDemoRig: the mesh's resolution and parts (HeadMeshOptions: skinColumns, skinRings, eyeRings,
/// eyeSegments, mouthInterior, eyeballs) plus the units and the pose strength. The defaults give 4,906 vertices
/// (4,285 skin, 2 x 162 eyeball, 2 x 68 teeth, 161 mouth bag) and 45 poses; every combination of values is
/// deterministic (the same options always give a bit-identical rig).
struct DemoRigOptions : demo::HeadMeshOptions {
  /// Uniform scale applied to positions and displacements: 1 keeps centimetres; 0.01 gives metres.
  double scale = 1.0;
  /// Multiplies every pose's displacement; 1 gives the plausible full-strength expressions described at
  /// makeDemoRig (a smile moves the mouth corners about 1 cm, jawOpen turns the jaw 15 degrees).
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

}  // namespace blendmap::core
