#include "core/export/retarget_folder.h"

#include <cmath>
#include <filesystem>
#include <unordered_map>

#include "core/util/error.h"
#include "core/util/json.h"
#include "core/util/text_file.h"

namespace blendmap::core {

CurveTable parseCurvesCsv(const std::string& text, const std::string& source) {
  CurveTable t;
  std::vector<std::vector<double>> rows;
  size_t pos = 0;
  int line = 0;
  bool header = false;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + pos, end - pos);
    pos = end + 1;
    ++line;
    if (l.empty() || l == "\r" || l[0] == '#') continue;
    const std::vector<std::string> fields = splitFields(l);
    const std::string at = source + ":" + std::to_string(line) + ": ";
    if (!header) {
      if (fields.empty() || fields[0] != "frame")
        throw Error(at + "expected the header `frame,<pose>,...` of a blendmap curves.csv");
      t.poseNames.assign(fields.begin() + 1, fields.end());
      if (t.poseNames.empty()) throw Error(at + "the header names no pose");
      header = true;
      continue;
    }
    if (fields.size() != t.poseNames.size() + 1)
      throw Error(at + "has " + std::to_string(fields.size()) + " fields, the header " +
                  std::to_string(t.poseNames.size() + 1));
    long frame = 0;
    if (!parseInt(fields[0], frame)) throw Error(at + "the frame '" + fields[0] + "' is not an integer");
    t.frameNumbers.push_back(static_cast<int>(frame));
    std::vector<double> row(t.poseNames.size());
    for (size_t p = 0; p < row.size(); ++p)
      if (!parseDouble(fields[p + 1], row[p]))
        throw Error(at + "the weight of '" + t.poseNames[p] + "' ('" + fields[p + 1] + "') is not a number");
    rows.push_back(std::move(row));
  }
  if (!header) throw Error(source + ": empty; expected a blendmap curves.csv");
  if (rows.empty()) throw Error(source + ": has a header but no frames");
  t.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(t.poseNames.size()));
  for (size_t f = 0; f < rows.size(); ++f)
    for (size_t p = 0; p < t.poseNames.size(); ++p) t.values(f, p) = rows[f][p];
  return t;
}

RetargetFolder readRetargetFolder(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw Error(dir + ": no such folder; --from takes the output folder of `blendmap retarget --out`");
  const std::filesystem::path d(dir);
  RetargetFolder f;
  f.dir = dir;
  const std::string curves = (d / "curves.csv").string();
  const std::string report = (d / "report.json").string();
  const std::string mesh = (d / "mesh.pc2").string();
  for (const std::string& p : {curves, report, mesh})
    if (!std::filesystem::exists(p, ec))
      throw Error(p + ": missing; is " + dir + " the output folder of `blendmap retarget --out`?");
  f.curves = parseCurvesCsv(readTextFile(curves, "curves"), curves);
  const Json r = Json::parseFile(report);
  f.fps = r.numberOr("fps", 0.0);
  if (!(f.fps > 0.0) || !std::isfinite(f.fps)) throw Error(report + ": has no positive \"fps\"");
  f.solver = r.stringOr("solver", "");
  if (const Json* g = r.find("graph"); g && g->isObject()) f.graphKind = g->stringOr("kind", "");
  if (const Json* b = r.find("blend"); b && b->isObject()) {
    f.blendKnown = true;
    f.blend.radius = b->numberOr("radius", f.blend.radius);
    f.blend.maxFeatures = static_cast<int>(b->numberOr("max_features", f.blend.maxFeatures));
    f.blend.geodesic = b->boolOr("geodesic", f.blend.geodesic);
    f.blend.ownVertex = b->boolOr("own_vertex", f.blend.ownVertex);
    f.partitionBlend = b->stringOr("mode", "partition") == "partition" && !b->boolOr("consensus_off_surface", false);
    if (!(f.blend.radius > 0.0) || f.blend.maxFeatures < 1)
      throw Error(report + ": \"blend\" has a radius or max_features out of range");
  }
  f.meshHeader = readPc2Header(mesh);
  if (f.meshHeader.samples != static_cast<int32_t>(f.curves.frameNumbers.size()))
    throw Error(mesh + " has " + std::to_string(f.meshHeader.samples) + " frames but " + curves + " has " +
                std::to_string(f.curves.frameNumbers.size()) + " (files of different runs?)");
  return f;
}

Eigen::MatrixXd curvesForRig(const RetargetFolder& folder, const Rig& rig) {
  const std::string mesh = (std::filesystem::path(folder.dir) / "mesh.pc2").string();
  if (folder.meshHeader.points != rig.numVertices())
    throw Error(mesh + " has " + std::to_string(folder.meshHeader.points) + " points but the rig " + rig.source +
                " has " + std::to_string(rig.numVertices()) + " vertices; give the --rig the take was retargeted on");
  const CurveTable& c = folder.curves;
  std::unordered_map<std::string, int> column;
  for (size_t i = 0; i < c.poseNames.size(); ++i) column[c.poseNames[i]] = static_cast<int>(i);
  Eigen::MatrixXd out(c.values.rows(), rig.numPoses());
  for (int p = 0; p < rig.numPoses(); ++p) {
    auto it = column.find(rig.poseNames[p]);
    if (it == column.end())
      throw Error(folder.dir + "/curves.csv has no curve for the rig's pose '" + rig.poseNames[p] +
                  "'; give the --rig the take was retargeted on");
    out.col(p) = c.values.col(it->second);
  }
  if (static_cast<int>(c.poseNames.size()) != rig.numPoses())
    throw Error(folder.dir + "/curves.csv has " + std::to_string(c.poseNames.size()) + " curves but the rig " +
                rig.source + " has " + std::to_string(rig.numPoses()) + " poses");
  return out;
}

}  // namespace blendmap::core
