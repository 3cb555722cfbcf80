#pragma once
// Which rig vertex each marker sits on.
//
// A map file is a CSV `marker,vertex` (0-based rig vertex index) with a header. Without a map, markers named
// `v<index>` map to that vertex (the convention `blendmap synth` and dense takes use).

#include <string>
#include <vector>

#include "core/formats/take.h"

namespace blendmap::core {

struct MarkerMap {
  std::vector<std::string> markers;  ///< marker names
  std::vector<int> vertices;         ///< rig vertex of each marker, same length
  std::string source;                ///< file it was read from ("" when made in memory)
  std::vector<int> lines;            ///< 1-based line of each marker's row in `source` (empty, or 0: not from a file)
  int find(const std::string& marker) const;
};

/// Reads a map CSV; `numVertices` bounds the indices (errors name the file and line).
MarkerMap readMarkerMap(const std::string& path, int numVertices);
/// CSV text of a map (header `marker,vertex`).
std::string markerMapCsvText(const MarkerMap& map);

/// The rig vertex of every marker of the take, in the take's marker order. Markers neither in `map` (may be null)
/// nor named `v<index>` are an error that lists them; when the map has rows that match no take marker (a damaged
/// row), the error names the map file and the first such row instead of blaming the take.
std::vector<int> resolveMarkerVertices(const Take& take, const MarkerMap* map, int numVertices);

}  // namespace blendmap::core
