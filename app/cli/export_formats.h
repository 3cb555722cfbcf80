#pragma once
// The DCC exports of a retarget output folder, shared by `blendmap export` (one format) and `blendmap retarget
// --export glb,anim,livelink,mdd` (several, beside the results): the options both declare and the writer per format.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/export/retarget_folder.h"
#include "core/formats/rig.h"

namespace blendmap::app {

/// The formats, in the order `--export` lists them.
const std::vector<std::string>& exportFormats();

/// What an export needs beyond the folder and the rig.
struct ExportSettings {
  std::string rigUnit;                   ///< glb: cm, mm or m ("" = guess from the head's size and say so)
  std::string channelMap;                ///< livelink: channel map JSON ("" = the built-in map)
  std::string animNode = "blendShape1";  ///< anim: the Maya blendShape node
  bool quiet = false;                    ///< print nothing but errors
};

/// Declares --rig-unit, --channel-map and --anim-node on a command.
void declareExportSettings(CLI::App& app, ExportSettings& settings);

/// Writes `format` of the retarget folder (readRetargetFolder; solved on `rig`) to `out`, atomically; returns one line
/// saying what was written. Throws Error naming the file or the problem (an unknown format, a rig not the run's).
std::string exportRetargetFolder(const core::RetargetFolder& folder, const core::Rig& rig, const std::string& format,
                                 const std::string& out, const ExportSettings& settings);

/// The file name `retarget --export` gives a format in the output folder (result.glb, result.anim,
/// result_livelink.csv, result.mdd).
std::string exportFileName(const std::string& format);

}  // namespace blendmap::app
