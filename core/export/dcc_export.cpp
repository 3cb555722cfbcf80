#include "core/export/dcc_export.h"

#include "core/export/gltf_export.h"
#include "core/export/livelink_export.h"
#include "core/export/maya_anim.h"
#include "core/export/mdd.h"
#include "core/export/rig_unit.h"
#include "core/formats/pc2.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/format.h"

namespace blendmap::core {

const std::vector<std::string>& dccExportFormats() {
  static const std::vector<std::string> formats = {"glb", "anim", "livelink", "mdd"};
  return formats;
}

std::string dccExportFileName(const std::string& format) {
  if (format == "livelink") return "result_livelink.csv";
  return "result." + format;
}

std::string exportRetargetFolder(const RetargetFolder& folder, const Rig& rig, const std::string& format,
                                 const std::string& out, const DccExportSettings& settings) {
  const std::string& from = folder.dir;
  const Eigen::MatrixXd curves = curvesForRig(folder, rig);  // checks the vertex count and pose names too
  const std::string& unit = settings.rigUnit;
  const std::string& channelMap = settings.channelMap;
  const std::string& animNode = settings.animNode;
  const size_t frames = folder.curves.frameNumbers.size();
  std::string what;
  if (format == "mdd") {
    const std::vector<Eigen::MatrixXd> meshes = readPc2(from + "/mesh.pc2");
    writeFileAtomic(out, [&](std::ostream& o) { writeMdd(o, meshes, folder.fps); });
    what = std::to_string(meshes.size()) + " frames of " + std::to_string(rig.numVertices()) + " points at " +
           fmt("%g", folder.fps) + " fps, rig units";
  } else if (format == "glb") {
    const bool guessed = unit.empty();
    const RigUnit u = guessed ? guessRigUnit(rig) : parseRigUnit(unit);
    std::vector<double> times(frames);
    const int first = folder.curves.frameNumbers.front();
    for (size_t f = 0; f < frames; ++f) times[f] = (folder.curves.frameNumbers[f] - first) / folder.fps;
    GltfExportOptions o;
    o.metresPerUnit = metresPerUnit(u);
    writeFileAtomic(out, gltfBinary(rig, curves, times, o));
    what = std::to_string(rig.numPoses()) + " morph targets, " + std::to_string(frames) + " keys at " +
           fmt("%g", folder.fps) + " fps, rig unit " + rigUnitName(u);
    if (guessed)
      what += std::string(" (rig unit guessed as ") + rigUnitName(u) + " from the head's " +
              fmt("%.4g", rig.diagonal()) + "-unit bounding box; --rig-unit to override)";
  } else if (format == "livelink") {
    const ChannelMap map =
        channelMap.empty() ? defaultChannelMap(rig.poseNames) : readChannelMap(channelMap, rig.poseNames);
    writeFileAtomic(out, liveLinkCsv(curves, folder.fps, map));
    const std::vector<std::string> unmapped = map.unmapped();
    what = std::to_string(frames) + " frames at " + fmt("%g", folder.fps) + " fps, " +
           std::to_string(liveLinkBlendShapeNames().size() - unmapped.size()) + " of " +
           std::to_string(liveLinkBlendShapeNames().size()) + " ARKit channels mapped";
    if (!unmapped.empty()) {
      what += "; written 0:";
      for (const std::string& n : unmapped) what += " " + n;
    }
  } else if (format == "anim") {
    writeFileAtomic(out, mayaAnim(curves, rig.poseNames, folder.fps, animNode));
    what = std::to_string(rig.numPoses()) + " curves on " + animNode + ", " + std::to_string(frames) +
           " linear keys each, timeUnit " + mayaTimeUnit(folder.fps);
  } else {
    throw Error("unknown export format '" + format + "'; use glb, mdd, livelink or anim");
  }
  return what;
}

}  // namespace blendmap::core
