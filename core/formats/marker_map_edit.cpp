#include "core/formats/marker_map_edit.h"

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace blendmap::core {

MarkerMap loadMarkerMap(const std::string& path, int numVertices) {
  return readMarkerMap(path, numVertices);
}

void setMarkerVertex(MarkerMap& map, const std::string& marker, int vertex, int numVertices) {
  if (vertex < 0 || vertex >= numVertices)
    throw Error("vertex " + std::to_string(vertex) + " for marker '" + marker + "' is outside the rig (0.." +
                std::to_string(numVertices - 1) + ")");
  if (marker.empty() || marker.find_first_of(",\n\r") != std::string::npos)
    throw Error("a marker name must be non-empty and hold no comma or line break");
  const int k = map.find(marker);
  if (k >= 0) {
    map.vertices[k] = vertex;
  } else {
    map.markers.push_back(marker);
    map.vertices.push_back(vertex);
    if (!map.lines.empty()) map.lines.push_back(0);  // not from the file
  }
}

bool removeMarker(MarkerMap& map, const std::string& marker) {
  const int k = map.find(marker);
  if (k < 0) return false;
  map.markers.erase(map.markers.begin() + k);
  map.vertices.erase(map.vertices.begin() + k);
  if (k < static_cast<int>(map.lines.size())) map.lines.erase(map.lines.begin() + k);
  return true;
}

void saveMarkerMap(const MarkerMap& map, const std::string& path, const std::string& comment) {
  std::string text;
  if (!comment.empty()) {
    for (size_t a = 0; a < comment.size();) {
      const size_t b = comment.find('\n', a);
      text += "# " + comment.substr(a, b == std::string::npos ? std::string::npos : b - a) + "\n";
      if (b == std::string::npos) break;
      a = b + 1;
    }
  }
  writeFileAtomic(path, text + markerMapCsvText(map));
}

}  // namespace blendmap::core
