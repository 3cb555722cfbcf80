// blendmap export: a retarget's results in a format a DCC opens without a script (issue 12).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include "app/cli/commands.h"
#include "app/options/command_line.h"
#include "app/options/option_spec.h"
#include "core/export/gltf_export.h"
#include "core/export/livelink_export.h"
#include "core/export/maya_anim.h"
#include "core/export/mdd.h"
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
      "node (--anim-node) whose targets are the rig's pose names.",
      "blendmap export");
  setSynopsis(a,
              "blendmap export --from <retarget out dir> --rig <rig> --format glb|mdd|livelink|anim --out <file> "
              "[--rig-unit cm|mm|m] "
              "[--channel-map map.json]");
  std::string from, rigPath, format, out, unit, channelMap, animNode = "blendShape1";
  bool quiet = false;
  add(a, TextOption{"from", "DIR", "output folder of `blendmap retarget --out` (curves.csv, mesh.pc2, report.json)"},
      from);
  add(a, TextOption{"rig", "PATH", "the rig folder or rig.json the take was retargeted on"}, rigPath);
  add(a, ChoiceOption{"format", "", {"glb", "mdd", "livelink", "anim"}, "what to write"}, format);
  add(a, TextOption{"out", "PATH", "output file"}, out);
  add(a,
      ChoiceOption{"rig-unit", "", core::kRigUnitNames.names(), "the rig's length unit (glb)",
                   "guessed from the head's size"},
      unit);
  add(a,
      TextOption{"channel-map", "PATH",
                 "livelink: JSON of ARKit name <- rig pose(s), gain, offset, clamp (see core/export/livelink_export.h)",
                 "ARKit and ICT-style _L/_R names"},
      channelMap);
  add(a, TextOption{"anim-node", "NAME", "anim: the Maya blendShape node the curves are for", "blendShape1"}, animNode);
  add(a, FlagOption{"quiet", "print nothing but errors"}, quiet);
  if (!parseCommandLine(a, args)) return 0;
  for (const char* name : {"from", "rig", "format", "out"}) require(a, name);
  const auto t0 = std::chrono::steady_clock::now();
  const core::RetargetFolder folder = core::readRetargetFolder(from);
  const core::Rig rig = core::loadRig(rigPath);
  const Eigen::MatrixXd curves = core::curvesForRig(folder, rig);  // checks the vertex count and pose names too
  const size_t frames = folder.curves.frameNumbers.size();
  std::string what;
  if (format == "mdd") {
    const std::vector<Eigen::MatrixXd> meshes = core::readPc2(from + "/mesh.pc2");
    core::writeFileAtomic(out, [&](std::ostream& o) { core::writeMdd(o, meshes, folder.fps); });
    what = std::to_string(meshes.size()) + " frames of " + std::to_string(rig.numVertices()) + " points at " +
           core::fmt("%g", folder.fps) + " fps, rig units";
  } else if (format == "glb") {
    const bool guessed = unit.empty();
    const core::RigUnit u = guessed ? core::guessRigUnit(rig) : core::parseRigUnit(unit);
    if (guessed && !quiet)
      std::printf(
          "blendmap export: rig unit guessed as %s from the head's %.4g-unit bounding box (--rig-unit to "
          "override)\n",
          core::rigUnitName(u), rig.diagonal());
    std::vector<double> times(frames);
    const int first = folder.curves.frameNumbers.front();
    for (size_t f = 0; f < frames; ++f) times[f] = (folder.curves.frameNumbers[f] - first) / folder.fps;
    core::GltfExportOptions o;
    o.metresPerUnit = core::metresPerUnit(u);
    core::writeFileAtomic(out, core::gltfBinary(rig, curves, times, o));
    what = std::to_string(rig.numPoses()) + " morph targets, " + std::to_string(frames) + " keys at " +
           core::fmt("%g", folder.fps) + " fps, rig unit " + core::rigUnitName(u);
  } else if (format == "livelink") {
    const core::ChannelMap map =
        channelMap.empty() ? core::defaultChannelMap(rig.poseNames) : core::readChannelMap(channelMap, rig.poseNames);
    core::writeFileAtomic(out, core::liveLinkCsv(curves, folder.fps, map));
    const std::vector<std::string> unmapped = map.unmapped();
    what = std::to_string(frames) + " frames at " + core::fmt("%g", folder.fps) + " fps, " +
           std::to_string(core::liveLinkBlendShapeNames().size() - unmapped.size()) + " of " +
           std::to_string(core::liveLinkBlendShapeNames().size()) + " ARKit channels mapped";
    if (!unmapped.empty()) {
      what += "; written 0:";
      for (const std::string& n : unmapped) what += " " + n;
    }
  } else if (format == "anim") {
    core::writeFileAtomic(out, core::mayaAnim(curves, rig.poseNames, folder.fps, animNode));
    what = std::to_string(rig.numPoses()) + " curves on " + animNode + ", " + std::to_string(frames) +
           " linear keys each, timeUnit " + core::mayaTimeUnit(folder.fps);
  } else {
    throw core::Error("unknown export format '" + format + "'; use glb, mdd, livelink or anim");
  }
  if (!quiet)
    std::printf("blendmap export: wrote %s (%s) in %.0f ms\n", out.c_str(), what.c_str(),
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}

}  // namespace blendmap::app
