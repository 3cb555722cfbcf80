// blendmap export: a retarget's results in a format a DCC opens without a script (issue 12).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include "app/cli/commands.h"
#include "app/cli/export_formats.h"
#include "app/cli/progress.h"
#include "app/cli/rig_cache_options.h"
#include "app/options/command_line.h"
#include "app/options/option_spec.h"
#include "core/export/retarget_folder.h"
#include "core/export/rig_unit.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/format.h"

namespace blendmap::app {

int runExport(const std::vector<std::string>& args) {
  using namespace options;
  CLI::App a(
      "Exports a retarget output folder for DCC tools. glb: the rig as a glTF 2.0 binary, its poses as morph targets\n"
      "(names in extras.targetNames) keyed by curves.csv at the take's frame rate, in metres. mdd: mesh.pc2 as a\n"
      "big-endian MDD point cache (rig units) for Houdini and Blender. livelink: curves.csv as a Live Link Face CSV\n"
      "for Unreal (the 52 ARKit channels from the rig's poses by --channel-map or the built-in map for ARKit and\n"
      "ICT-style _L/_R names; head and eye rotations 0). anim: curves.csv as Maya .anim curves for a blendShape\n"
      "node (--anim-node) whose targets are the rig's pose names. --split (glb): the local mapping as split shapes\n"
      "instead of the rig's poses: by features (exact: plays back as mesh.pc2) or by regions (re-fitted weights).",
      "blendmap export");
  setSynopsis(a,
              "blendmap export --from <retarget out dir> --rig <rig> --format glb|mdd|livelink|anim --out <file> "
              "[--rig-unit cm|mm|m]\n"
              "                       [--channel-map map.json] [--anim-node blendShape1] [--split features|regions:K]");
  std::string from, rigPath, format, out;
  core::DccExportSettings settings;
  bool quiet = false;
  add(a, TextOption{"from", "DIR", "output folder of `blendmap retarget --out` (curves.csv, mesh.pc2, report.json)"},
      from);
  add(a, TextOption{"rig", "PATH", "the rig folder or rig.json the take was retargeted on"}, rigPath);
  add(a, ChoiceOption{"format", "", core::dccExportFormats(), "what to write"}, format);
  add(a, TextOption{"out", "PATH", "output file"}, out);
  declareExportSettings(a, settings);
  add(a, FlagOption{"quiet", "print nothing but errors (no progress either)"}, quiet);
  RigCacheValues cache;
  declareRigCacheOptions(a, cache);
  if (!parseCommandLine(a, args)) return 0;
  for (const char* name : {"from", "rig", "format", "out"}) require(a, name);
  const auto t0 = std::chrono::steady_clock::now();
  ProgressReporter progress("export", "%", quiet);
  progress.update(0, 100, "reading " + from);
  const core::RetargetFolder folder = core::readRetargetFolder(from);  // a wrong folder fails before the rig loads
  core::RigLoadOptions rigOptions;
  rigOptions.progress = [&](int done, int total) {
    return progress.update(10.0 + 50.0 * done / total, 100, "loading rig");
  };
  const core::Rig rig = core::loadRigCached(rigPath, rigOptions, cache.options());
  progress.update(60, 100, "writing " + format);
  const std::string what = core::exportRetargetFolder(folder, rig, format, out, settings);
  progress.finish();
  if (!quiet)
    std::printf("blendmap export: wrote %s (%s) in %.0f ms\n", out.c_str(), what.c_str(),
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}

}  // namespace blendmap::app
