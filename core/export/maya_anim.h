#pragma once
// Maya .anim curves (the animImportExport plug-in's format, Maya's "Anim File Format" reference) for a blendShape
// node's weights (issue 12): a header (animVersion 1.1, timeUnit from the take's rate), then per pose one
// `anim weight.<pose> <pose> <node> 0 1 <index>;` block whose animData has time input, unitless output, constant
// infinity and one linear key per frame (`<frame> <value> linear linear 1 1 0;`, frames counted from 1). Import it
// onto the blendShape node whose target aliases are the rig's pose names (README: the one-line MEL snippet).
//
// Maya names rates, it does not take numbers: film 24, pal 25, ntsc 30, show 48, palf 50, ntscf 60 frames per second.
// A take at another rate is refused with the nearest of them to resample to.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace blendmap::core {

/// Maya's name for `fps` (film, pal, ntsc, show, palf, ntscf). Throws Error for any other rate, naming the nearest.
std::string mayaTimeUnit(double fps);

/// The .anim text: `curves` is frames by poses (unitless weights), `poseNames` the blendShape target aliases, `node`
/// the blendShape node's name. Throws Error for an empty take, mismatched sizes, a pose name Maya cannot use as an
/// attribute name, or a rate Maya has no name for.
std::string mayaAnim(const Eigen::MatrixXd& curves, const std::vector<std::string>& poseNames, double fps,
                     const std::string& node = "blendShape1");

}  // namespace blendmap::core
