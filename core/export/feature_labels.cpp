#include "core/export/feature_labels.h"

#include <cmath>
#include <unordered_map>

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

FeatureLabels parseFeatureLabels(const std::string& text, const std::string& source, const Rig& rig) {
  FeatureLabels t;
  std::unordered_map<std::string, int> poseIndex;
  for (int p = 0; p < rig.numPoses(); ++p) poseIndex[rig.poseNames[p]] = p;
  size_t pos = 0;
  int line = 0;
  bool header = false, global = false;
  size_t columns = 0;
  size_t inFrame = 0;  // rows read of the current frame
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view l(text.data() + pos, end - pos);
    pos = end + 1;
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (l.empty()) continue;
    if (l[0] == '#') {
      if (l.find("solver global") != std::string_view::npos) global = true;
      continue;
    }
    const std::string at = source + ":" + std::to_string(line) + ": ";
    const std::vector<std::string> fields = splitFields(l);
    if (!header) {
      if (fields.size() < 8 || fields[0] != "frame" || fields[3] != "pose_a" || fields[7] != "wb" ||
          (fields.size() - 8) % 2 != 0)
        throw Error(at + "expected the header `frame,marker,vertex,pose_a,pose_b,w0,wa,wb` of a blendmap labels.csv");
      columns = fields.size();
      t.slots = 2 + static_cast<int>((columns - 8) / 2);
      header = true;
      continue;
    }
    if (fields.size() != columns)
      throw Error(at + "has " + std::to_string(fields.size()) + " fields, the header " + std::to_string(columns));
    long frame = 0, vertex = 0;
    if (!parseInt(fields[0], frame)) throw Error(at + "the frame '" + fields[0] + "' is not an integer");
    if (!parseInt(fields[2], vertex) || vertex < 0 || vertex >= rig.numVertices())
      throw Error(at + "the vertex '" + fields[2] + "' is not a vertex of the rig " + rig.source + " (" +
                  std::to_string(rig.numVertices()) + " vertices); give the --rig the take was retargeted on");
    if (t.frameNumbers.empty() || frame != t.frameNumbers.back()) {
      if (!t.frameNumbers.empty() && inFrame != t.vertices.size())
        throw Error(at + "frame " + std::to_string(t.frameNumbers.back()) + " has " + std::to_string(inFrame) +
                    " features, the first frame " + std::to_string(t.vertices.size()));
      t.frameNumbers.push_back(static_cast<int>(frame));
      inFrame = 0;
    }
    if (t.frameNumbers.size() == 1) {
      t.markers.push_back(fields[1]);
      t.vertices.push_back(static_cast<int>(vertex));
    } else if (inFrame >= t.vertices.size() || fields[1] != t.markers[inFrame] || vertex != t.vertices[inFrame]) {
      throw Error(at + "marker '" + fields[1] + "' is not the frame's feature " + std::to_string(inFrame + 1) +
                  " as in the first frame (a file of another run, or edited?)");
    }
    ++inFrame;
    for (int q = 0; q < t.slots; ++q) {
      const size_t poseColumn = q < 2 ? 3 + q : 8 + 2 * (q - 2);
      const size_t weightColumn = q < 2 ? 6 + q : 9 + 2 * (q - 2);
      auto it = poseIndex.find(fields[poseColumn]);
      if (it == poseIndex.end())
        throw Error(at + "pose '" + fields[poseColumn] + "' is not a pose of the rig " + rig.source +
                    "; give the --rig the take was retargeted on");
      double w = 0.0;
      if (!parseDouble(fields[weightColumn], w) || !std::isfinite(w))
        throw Error(at + "the weight '" + fields[weightColumn] + "' is not a number");
      t.poses.push_back(it->second);
      t.weights.push_back(static_cast<float>(w));
    }
  }
  if (global)
    throw Error(source +
                ": the run used the global solver, which has no pose sets; its curves.csv is the result "
                "already (export without --split)");
  if (!header) throw Error(source + ": empty; expected a blendmap labels.csv");
  if (t.frameNumbers.empty()) throw Error(source + ": has a header but no rows");
  if (inFrame != t.vertices.size())
    throw Error(source + ": the last frame has " + std::to_string(inFrame) + " features, the first " +
                std::to_string(t.vertices.size()) + " (truncated?)");
  return t;
}

}  // namespace blendmap::core
