#pragma once
// Which rig vertex each marker sits on.
//
// A map file is a CSV `marker,vertex` (0-based rig vertex index) with a header, or `marker,x,y,z`: a point on the
// rig's neutral (rig units) that snaps to the nearest vertex, so one map serves several exports of a face whose
// vertex order differs (a glTF export splits and welds vertices; issue 12). Without a map, markers named `v<index>`
// map to that vertex (the convention `blendmap synth` and dense takes use).

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "core/formats/take.h"

namespace blendmap::core {

struct MarkerMap {
  std::vector<std::string> markers;  ///< marker names
  std::vector<int> vertices;         ///< rig vertex of each marker, same length
  std::string source;                ///< file it was read from ("" when made in memory)
  std::vector<int> lines;            ///< 1-based line of each marker's row in `source` (empty, or 0: not from a file)
  /// Per marker: how far its point was from the vertex it snapped to (rig units); 0 for rows that name a vertex.
  /// Empty for maps made in memory.
  std::vector<double> snapDistance;
  bool byPosition = false;  ///< the file gave points (`marker,x,y,z`), not vertex indices
  int find(const std::string& marker) const;
};

/// Reads a map CSV; `numVertices` bounds the indices (errors name the file and line). A map by position needs the
/// rig's `neutral` (#V by 3) to snap to; without it such a map is an error saying so.
MarkerMap readMarkerMap(const std::string& path, int numVertices, const Eigen::MatrixXd* neutral = nullptr);

/// The vertex of `neutral` (#V by 3) nearest to `point`, and its distance.
std::pair<int, double> nearestVertex(const Eigen::MatrixXd& neutral, const Eigen::RowVector3d& point);
/// CSV text of a map (header `marker,vertex`).
std::string markerMapCsvText(const MarkerMap& map);

/// The rig vertex of every marker of the take, in the take's marker order. Markers neither in `map` (may be null)
/// nor named `v<index>` are an error that lists them; when the map has rows that match no take marker (a damaged
/// row), the error names the map file and the first such row instead of blaming the take.
std::vector<int> resolveMarkerVertices(const Take& take, const MarkerMap* map, int numVertices);

}  // namespace blendmap::core
