#include "core/export/dcc_export.h"

#include "core/export/feature_labels.h"
#include "core/export/gltf_export.h"
#include "core/export/livelink_export.h"
#include "core/export/maya_anim.h"
#include "core/export/mdd.h"
#include "core/export/rig_unit.h"
#include "core/formats/pc2.h"
#include "core/mesh/mesh_topology.h"
#include "core/model/feature_graph.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/format.h"
#include "core/util/text_file.h"

#include <filesystem>

namespace blendmap::core {

const std::vector<std::string>& dccExportFormats() {
  static const std::vector<std::string> formats = {"glb", "anim", "livelink", "mdd"};
  return formats;
}

std::string dccExportFileName(const std::string& format) {
  if (format == "livelink") return "result_livelink.csv";
  return "result." + format;
}

namespace {

// Split shapes of the folder's run: labels.csv and the blend rebuilt on the rig with the run's options.
SplitShapes splitShapes(const RetargetFolder& folder, const Rig& rig, const std::string& split) {
  const SplitSpec spec = parseSplitSpec(split);
  if (!folder.partitionBlend)
    throw Error(folder.dir +
                "/report.json: the run used a variant blend (--blend per-pose or consensus off the "
                "surface), which split shapes cannot reproduce; re-run with the default blend");
  const std::string path = (std::filesystem::path(folder.dir) / "labels.csv").string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(path + ": missing; --split needs the run's labels.csv");
  const FeatureLabels labels = parseFeatureLabels(readTextFile(path, "labels"), path, rig);
  if (labels.numFrames() != static_cast<int>(folder.curves.frameNumbers.size()))
    throw Error(path + " has " + std::to_string(labels.numFrames()) + " frames but curves.csv has " +
                std::to_string(folder.curves.frameNumbers.size()) + " (files of different runs?)");
  const std::vector<Eigen::MatrixXd> meshes = readPc2((std::filesystem::path(folder.dir) / "mesh.pc2").string());
  const MeshTopology topology = buildMeshTopology(rig);
  const Blender blender(rig, topology, labels.vertices, folder.blend);
  if (!spec.regions) return splitByFeatures(rig, blender, labels, meshes);
  FeatureGraphOptions graphOptions;
  if (!folder.graphKind.empty()) graphOptions.kind = kGraphKindNames.parse(folder.graphKind);
  const FeatureGraph graph = buildFeatureGraph(rig, topology, labels.vertices, graphOptions);
  return splitByRegions(rig, blender, graph, labels, meshes, spec.numRegions);
}

}  // namespace

std::string exportRetargetFolder(const RetargetFolder& folder, const Rig& rig, const std::string& format,
                                 const std::string& out, const DccExportSettings& settings) {
  const std::string& from = folder.dir;
  const Eigen::MatrixXd curves = curvesForRig(folder, rig);  // checks the vertex count and pose names too
  const std::string& unit = settings.rigUnit;
  const std::string& channelMap = settings.channelMap;
  const std::string& animNode = settings.animNode;
  const size_t frames = folder.curves.frameNumbers.size();
  std::string what;
  if (!settings.split.empty() && format != "glb")
    throw Error("--split applies to --format glb (the other formats carry the rig's own poses' curves)");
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
    if (settings.split.empty()) {
      writeFileAtomic(out, gltfBinary(rig, curves, times, o));
      what = std::to_string(rig.numPoses()) + " morph targets, ";
    } else {
      const SplitShapes split = splitShapes(folder, rig, settings.split);
      writeFileAtomic(out, gltfBinary(rig, split, times, o));
      size_t stored = 0;
      for (const SplitShape& shape : split.shapes) stored += shape.vertices.size();
      what = std::to_string(split.shapes.size()) + " split shapes by " + split.kind + " (sparse, " +
             fmt("%.1f", static_cast<double>(stored) / std::max<size_t>(1, split.shapes.size())) +
             " vertices each on average), residual against mesh.pc2 RMS " + fmt("%.3g", split.residualRms) + ", max " +
             fmt("%.3g", split.residualMax) + " rig units, ";
      // By features the sum is the blend itself; a large residual means the rig or the blend is not the run's.
      if (split.kind == "features" && split.residualMax > 1e-4 * rig.diagonal())
        what += "NOT the blend of this run (was it retargeted on another rig or blend?), ";
    }
    what += std::to_string(frames) + " keys at " + fmt("%g", folder.fps) + " fps, rig unit " + rigUnitName(u);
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
