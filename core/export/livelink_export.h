#pragma once
// Epic's Live Link Face CSV for Unreal (issue 12): the file the Live Link Face app records, so Unreal's Live Link
// and MetaHuman pipelines take a retarget as they take a recording. Layout (formats/livelink.h reads the same):
// `Timecode,BlendShapeCount,` then the 52 ARKit blend shapes in Epic's column order, then the nine head and eye
// rotations (HeadYaw ... RightEyeRoll), written 0: blendmap does not solve them. One row per frame, the timecode
// HH:MM:SS:FF.fff at the take's rate from 00:00:00:00.000, values with ten decimals as the app writes them.
//
// Which rig poses drive an ARKit channel is a channel map: per ARKit name, a weighted sum of rig pose curves, then
// gain, offset and a clamp. The default map inverts formats/livelink.h's binding: the rig pose arkitToRigName names
// (EyeBlinkLeft <- eyeBlink_L), else the name with its first letter lowered (JawLeft <- jawLeft, as ICT-FaceKit has
// it), else the mean of that name's _L and _R (BrowInnerUp <- browInnerUp_L, browInnerUp_R). A Live Link take bound to
// an ICT-style rig and exported back so gives its curves again. A channel without a source is written 0 and listed.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace blendmap::core {

/// The 52 ARKit blend shapes in Epic's column order.
const std::vector<std::string>& liveLinkBlendShapeNames();
/// The nine head and eye rotations that follow them.
const std::vector<std::string>& liveLinkRotationNames();

/// One ARKit channel: value = clamp(gain * sum_s weight_s * curve(pose_s) + offset, lo, hi).
struct ChannelMapping {
  struct Source {
    int pose = -1;        ///< rig pose index
    double weight = 1.0;  ///< its share
  };
  std::vector<Source> sources;  ///< empty: the channel is written 0
  double gain = 1.0;
  double offset = 0.0;
  double lo = 0.0, hi = 1.0;  ///< clamp
};

/// A mapping per channel of liveLinkBlendShapeNames(), in that order.
struct ChannelMap {
  std::vector<ChannelMapping> channels;  ///< 52
  /// ARKit names with no source (written 0), for the export summary.
  std::vector<std::string> unmapped() const;
};

/// The default map for a rig with these pose names (see the header comment).
ChannelMap defaultChannelMap(const std::vector<std::string>& poseNames);

/// A channel map file (JSON):
///   {"defaults": true, "channels": {"JawOpen": {"poses": {"jawOpen": 1.0}, "gain": 1, "offset": 0,
///    "clamp": [0, 1]}, "BrowInnerUp": {"poses": {"browInnerUp_L": 0.5, "browInnerUp_R": 0.5}}, "TongueOut": {}}}
/// With "defaults" true (the default) the listed channels replace those of defaultChannelMap, else the others are 0.
/// `{}` or `"poses": {}` leaves a channel unmapped. Throws Error naming the file and the key for an unknown ARKit or
/// pose name, a non-finite number or a clamp whose low end exceeds its high end.
ChannelMap readChannelMap(const std::string& path, const std::vector<std::string>& poseNames);

/// The CSV text for `curves` (frames by rig poses, unitless weights) at `fps` frames per second. Throws Error for a
/// non-positive or non-finite fps, a map of another size or a pose index out of range.
std::string liveLinkCsv(const Eigen::MatrixXd& curves, double fps, const ChannelMap& map);

/// "HH:MM:SS:FF.fff" of frame `frame` at `fps` (FF: the frame within the second, with the sub-frame fraction).
std::string liveLinkTimecode(long frame, double fps);

}  // namespace blendmap::core
