#pragma once
// Making a marker map for a take whose markers were never on the rig (AnimFace's 41 markers on ICT-FaceKit):
//
//  1. Landmarks: a few named markers with a known rig vertex each (e.g. mouth corners, nose tip, eye corners, from
//     ICT-FaceKit's 68 Multi-PIE landmark vertices in vertex_indices.json).
//  2. A similarity transform (rotation, translation, uniform scale; Umeyama 1991) takes those markers on the chosen
//     frame onto their vertices on the rig neutral.
//  3. Every marker of that frame, transformed, snaps to the nearest candidate vertex (candidates: the face area,
//     so nothing lands on the eyeballs or teeth), landmark markers included (a marker near a landmark is rarely
//     exactly on it), unless `keepLandmarkVertices`.
//  4. Optionally, a few rounds of refinement: refit the similarity on all markers against their snapped vertices
//     (landmarks counted `landmarkWeight` times) and snap again.
// The result, plus per-marker distances, lets a user judge it (and correct single markers: marker_map_edit.h).

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "core/formats/marker_map.h"
#include "core/formats/rig.h"
#include "core/formats/take.h"

namespace blendmap::core {

struct MapLandmark {
  std::string marker;  ///< take marker name
  int vertex = -1;     ///< rig vertex it sits on
  std::string where;   ///< "landmarks.csv:4" where it was read (errors about it start with this; may be empty)

  MapLandmark() = default;
  MapLandmark(std::string marker_, int vertex_, std::string where_ = "")
      : marker(std::move(marker_)), vertex(vertex_), where(std::move(where_)) {}
};

struct MapFitOptions {
  std::vector<MapLandmark> landmarks;  ///< at least three, not collinear
  std::string landmarkSource;          ///< the landmark file, named by errors about the landmarks as a whole
  std::vector<int> candidates;         ///< vertices markers may snap to (empty: every vertex)
  int frame = -1;                      ///< take frame number to use (-1: the first frame)
  int refineIterations = 0;            ///< rounds of refit-and-snap on all markers (0: landmarks only)
  double landmarkWeight = 4.0;         ///< how many times a landmark counts in the refinement
  bool keepLandmarkVertices = false;   ///< landmark markers take their given vertex instead of snapping
};

struct MapFitResult {
  MarkerMap map;                                           ///< every take marker, in take order
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< x_rig = scale * R * x_take + t
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
  double landmarkRms = 0.0;              ///< RMS of the landmark fit, rig units
  std::vector<Eigen::Vector3d> aligned;  ///< each marker of the frame in rig space
  std::vector<double> snapDistance;      ///< distance from each aligned marker to its vertex, rig units
};

MapFitResult fitMarkerMap(const Take& take, const Rig& rig, const MapFitOptions& options);

/// Landmarks from a CSV `marker,vertex` or `marker,landmark` (a 0-based index into `landmarkVertices`, e.g.
/// ICT-FaceKit's idx_to_landmark_verts); extra columns (a comment) are ignored. Errors name the file and line, and
/// each landmark remembers its line (MapLandmark::where) for the errors fitMarkerMap reports about it.
std::vector<MapLandmark> readMapLandmarks(const std::string& path, const std::vector<int>& landmarkVertices,
                                          int numVertices);

/// ICT-FaceKit's landmark vertices: `idx_to_landmark_verts` of its vertex_indices.json. Every entry must be a whole
/// number from 0 to `numVertices` - 1 (no upper bound beyond int's when `numVertices` < 0); errors name the JSON
/// file and the entry.
std::vector<int> readIctLandmarkVertices(const std::string& vertexIndicesJson, int numVertices = -1);

/// The candidate vertex nearest to `p` (all vertices when `candidates` is empty).
int nearestVertex(const Rig& rig, const Eigen::Vector3d& p, const std::vector<int>& candidates);

}  // namespace blendmap::core
