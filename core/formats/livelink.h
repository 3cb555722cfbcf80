#pragma once
// Epic's Live Link Face CSV and how its ARKit curves drive a rig.
//
// Layout: `Timecode,BlendShapeCount,<52 ARKit curves in PascalCase>,HeadYaw,...` with timecodes HH:MM:SS:FF.fff
// (FF the frame within the second, .fff a sub-frame fraction). Recordings drop frames, so curves are resampled onto
// a uniform grid by timecode. ARKit -> rig names: lower-case the first letter and turn a Left/Right suffix into
// _L/_R (EyeBlinkLeft -> eyeBlink_L); failing that, the name with only its first letter lowered (JawLeft ->
// jawLeft, as ICT-FaceKit names it); a curve whose name the rig lacks but whose _L and _R the rig has (BrowInnerUp,
// CheekPuff on ICT-FaceKit) drives both.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/formats/rig.h"
#include "core/util/limits.h"

namespace blendmap::core {

struct LiveLinkTake {
  std::string source;
  double fps = 60.0;                  ///< rate of the resampled grid
  std::vector<std::string> channels;  ///< ARKit names as in the header (blend shapes and head/eye angles)
  Eigen::MatrixXd values;             ///< frames by channels, resampled
  int droppedFrames = 0;              ///< grid frames that had no row of their own (filled by interpolation)
};

/// Reads and resamples a Live Link Face CSV onto `fps` (the recording's rate when 0: taken from the timecodes).
/// Timecode fields out of range (hours 0-23, minutes and seconds 0-59, frames 0-999) and recordings whose
/// resampled grid would exceed `limits` are refused naming the line.
LiveLinkTake readLiveLinkCsv(const std::string& path, double fps = 60.0, const ReadLimits& limits = {});

/// "EyeBlinkLeft" -> "eyeBlink_L".
std::string arkitToRigName(const std::string& arkit);

struct CurveBinding {
  Eigen::MatrixXd weights;             ///< frames by rig poses, clamped to [0, 1]
  std::vector<std::string> unmatched;  ///< channels that drive nothing (head angles, TongueOut on ICT, ...)
  std::vector<std::string> undriven;   ///< rig poses no channel drives
};

/// Maps the take's channels onto the rig's poses.
CurveBinding bindLiveLink(const LiveLinkTake& take, const Rig& rig);

}  // namespace blendmap::core
