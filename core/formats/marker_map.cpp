#include "core/formats/marker_map.h"

#include <cmath>
#include <sstream>
#include <tuple>

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

int MarkerMap::find(const std::string& marker) const {
  for (size_t i = 0; i < markers.size(); ++i)
    if (markers[i] == marker) return static_cast<int>(i);
  return -1;
}

std::pair<int, double> nearestVertex(const Eigen::MatrixXd& neutral, const Eigen::RowVector3d& point) {
  Eigen::Index best = 0;
  const double d2 = (neutral.rowwise() - point).rowwise().squaredNorm().minCoeff(&best);
  return {static_cast<int>(best), std::sqrt(d2)};
}

MarkerMap readMarkerMap(const std::string& path, int numVertices, const Eigen::MatrixXd* neutral) {
  const std::string text = readTextFile(path, "marker map");
  std::istringstream in(text);
  std::string line;
  MarkerMap map;
  map.source = path;
  int lineNo = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineNo;
    auto f = splitFields(line);
    if (f.size() == 1 && f[0].empty()) continue;
    if (!f[0].empty() && f[0][0] == '#') continue;
    const std::string where = path + ":" + std::to_string(lineNo);
    if (!header) {
      header = true;
      if (f.size() >= 2 && toLower(f[0]) == "marker" && toLower(f[1]) == "vertex") continue;
      if (f.size() >= 4 && toLower(f[0]) == "marker" && toLower(f[1]) == "x" && toLower(f[2]) == "y" &&
          toLower(f[3]) == "z") {
        if (!neutral)
          throw Error(where + ": a map by position (marker,x,y,z) needs the rig to snap to; give it with --rig");
        map.byPosition = true;
        continue;
      }
      throw Error(where + ": a marker map starts with the header 'marker,vertex' (or 'marker,x,y,z')");
    }
    int vertex = -1;
    double distance = 0.0;
    if (map.byPosition) {
      if (f.size() < 4) throw Error(where + ": expected 'marker,x,y,z'");
      Eigen::RowVector3d p;
      for (int k = 0; k < 3; ++k)
        if (!parseDouble(f[1 + k], p[k]) || !std::isfinite(p[k]))
          throw Error(where + ": the coordinate '" + f[1 + k] + "' of marker '" + f[0] + "' is not a finite number");
      std::tie(vertex, distance) = nearestVertex(*neutral, p);
    } else {
      if (f.size() < 2) throw Error(where + ": expected 'marker,vertex'");
      long v;
      if (!parseInt(f[1], v)) throw Error(where + ": the vertex '" + f[1] + "' is not an integer");
      if (v < 0 || v >= numVertices)
        throw Error(where + ": vertex " + std::to_string(v) + " of marker '" + f[0] + "' is outside the rig (0.." +
                    std::to_string(numVertices - 1) + ")");
      vertex = static_cast<int>(v);
    }
    if (map.find(f[0]) >= 0) throw Error(where + ": marker '" + f[0] + "' is mapped twice");
    map.markers.push_back(f[0]);
    map.vertices.push_back(vertex);
    map.lines.push_back(lineNo);
    map.snapDistance.push_back(distance);
  }
  if (map.markers.empty()) throw Error(path + ": the marker map is empty");
  return map;
}

std::string markerMapCsvText(const MarkerMap& map) {
  std::string out = "marker,vertex\n";
  for (size_t i = 0; i < map.markers.size(); ++i) out += map.markers[i] + "," + std::to_string(map.vertices[i]) + "\n";
  return out;
}

std::vector<int> resolveMarkerVertices(const Take& take, const MarkerMap* map, int numVertices) {
  std::vector<int> out(take.numMarkers(), -1);
  std::vector<std::string> unmapped;
  for (int m = 0; m < take.numMarkers(); ++m) {
    const std::string& name = take.markerNames[m];
    if (map) {
      int k = map->find(name);
      if (k >= 0) {
        out[m] = map->vertices[k];
        continue;
      }
    }
    long v;
    if (name.size() > 1 && name[0] == 'v' && parseInt(name.substr(1), v)) {
      if (v < 0 || v >= numVertices)
        throw Error(take.source + ": marker '" + name + "' names vertex " + std::to_string(v) + " but the rig has " +
                    std::to_string(numVertices) + " vertices (wrong rig for this take?)");
      out[m] = static_cast<int>(v);
      continue;
    }
    unmapped.push_back(name);
  }
  if (!unmapped.empty()) {
    auto quotedList = [](const std::vector<std::string>& names) {
      std::string list;
      for (size_t i = 0; i < names.size() && i < 12; ++i) list += (i ? ", '" : "'") + names[i] + "'";
      if (names.size() > 12) list += ", ... (" + std::to_string(names.size()) + " in all)";
      return list;
    };
    const std::string markers = std::string(unmapped.size() > 1 ? "markers " : "marker ") + quotedList(unmapped);
    if (!map) throw Error(take.source + ": no rig vertex for " + markers + "; give a marker map with --map <map.csv>");
    // A map row naming no take marker beside a take marker without a row is most likely a damaged row: blame it.
    const std::string mapName = map->source.empty() ? std::string("the marker map") : map->source;
    for (size_t k = 0; k < map->markers.size(); ++k) {
      if (take.markerIndex(map->markers[k]) >= 0) continue;
      const int line = k < map->lines.size() ? map->lines[k] : 0;
      throw Error(mapName + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": the row for marker '" +
                  map->markers[k] + "' matches no marker of the take " + take.source + ", which has no row for " +
                  markers + "; is this row damaged or misspelt?");
    }
    throw Error(take.source + ": no rig vertex for " + markers + " in the marker map " + mapName +
                "; add them to the map");
  }
  return out;
}

}  // namespace blendmap::core
