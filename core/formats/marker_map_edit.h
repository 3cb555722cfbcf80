#pragma once
// Loading, correcting and saving a marker map: what the studio's "pick a marker, pick a vertex, save" needs from
// the library, so the studio adds only UI.

#include <string>

#include "core/formats/marker_map.h"

namespace blendmap::core {

/// Loads a map (readMarkerMap) for editing.
MarkerMap loadMarkerMap(const std::string& path, int numVertices);
/// Sets marker's vertex, adding the marker when it is new. Throws Error for a vertex outside [0, numVertices).
void setMarkerVertex(MarkerMap& map, const std::string& marker, int vertex, int numVertices);
/// Removes a marker; false when it was not in the map.
bool removeMarker(MarkerMap& map, const std::string& marker);
/// Saves atomically (a reader never sees half a file), with an optional `# comment` first line.
void saveMarkerMap(const MarkerMap& map, const std::string& path, const std::string& comment = "");

}  // namespace blendmap::core
