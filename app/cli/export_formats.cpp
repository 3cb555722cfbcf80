#include "app/cli/export_formats.h"

#include <cstdio>

#include "app/options/option_spec.h"
#include "core/export/gltf_export.h"
#include "core/export/livelink_export.h"
#include "core/export/maya_anim.h"
#include "core/export/mdd.h"
#include "core/export/retarget_folder.h"
#include "core/export/rig_unit.h"
#include "core/formats/pc2.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/format.h"

namespace blendmap::app {

const std::vector<std::string>& exportFormats() {
  static const std::vector<std::string> formats = {"glb", "anim", "livelink", "mdd"};
  return formats;
}

void declareExportSettings(CLI::App& a, ExportSettings& settings) {
  using namespace options;
  add(a,
      ChoiceOption{"rig-unit", "", core::kRigUnitNames.names(), "the rig's length unit (glb)",
                   "guessed from the head's size"},
      settings.rigUnit);
  add(a,
      TextOption{"channel-map", "PATH",
                 "livelink: JSON of ARKit name <- rig pose(s), gain, offset, clamp (see core/export/livelink_export.h)",
                 "ARKit and ICT-style _L/_R names"},
      settings.channelMap);
  add(a, TextOption{"anim-node", "NAME", "anim: the Maya blendShape node the curves are for", "blendShape1"},
      settings.animNode);
}

std::string exportFileName(const std::string& format) {
  if (format == "livelink") return "result_livelink.csv";
  return "result." + format;
}

std::string exportRetargetFolder(const core::RetargetFolder& folder, const core::Rig& rig, const std::string& format,
                                 const std::string& out, const ExportSettings& settings) {
  const std::string& from = folder.dir;
  const Eigen::MatrixXd curves = core::curvesForRig(folder, rig);  // checks the vertex count and pose names too
  const bool quiet = settings.quiet;
  const std::string& unit = settings.rigUnit;
  const std::string& channelMap = settings.channelMap;
  const std::string& animNode = settings.animNode;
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
  return what;
}

}  // namespace blendmap::app
