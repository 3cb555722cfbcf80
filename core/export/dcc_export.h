#pragma once
// The DCC exports of a retarget output folder (issue 12), one call per format, shared by `blendmap export`, `blendmap
// retarget --export` and the studio's File > Export: glb (gltf_export.h), anim (maya_anim.h), livelink
// (livelink_export.h) and mdd (mdd.h).

#include <string>
#include <vector>

#include "core/export/retarget_folder.h"
#include "core/formats/rig.h"

namespace blendmap::core {

/// The formats, in the order `--export` lists them.
const std::vector<std::string>& dccExportFormats();

/// The file name a format gets beside the results (result.glb, result.anim, result_livelink.csv, result.mdd).
std::string dccExportFileName(const std::string& format);

/// What an export needs beyond the folder and the rig.
struct DccExportSettings {
  std::string rigUnit;                   ///< glb: cm, mm or m ("" = guess from the head's size and say so)
  std::string channelMap;                ///< livelink: channel map JSON ("" = the built-in map)
  std::string animNode = "blendShape1";  ///< anim: the Maya blendShape node
  /// glb: "" = the rig's poses keyed by the rig curves; "features" or "regions[:K]" = split shapes
  /// (split_shapes.h) rebuilt from labels.csv and the run's blend options. Other formats refuse it.
  std::string split;
};

/// Writes `format` of the retarget folder (readRetargetFolder; solved on `rig`) to `out`, atomically; returns one
/// line saying what was written (and, for glb, the guessed unit). Throws Error naming the file or the problem (an
/// unknown format, a rig that is not the run's, a rate Maya has no name for).
std::string exportRetargetFolder(const RetargetFolder& folder, const Rig& rig, const std::string& format,
                                 const std::string& out, const DccExportSettings& settings = {});

}  // namespace blendmap::core
