#include "core/align/map_fit.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "core/align/alignment.h"
#include "core/util/checked.h"
#include "core/util/error.h"
#include "core/util/json.h"
#include "core/util/text_file.h"

namespace blendmap::core {

int nearestVertex(const Rig& rig, const Eigen::Vector3d& p, const std::vector<int>& candidates) {
  int best = -1;
  double bestD = std::numeric_limits<double>::infinity();
  auto consider = [&](int v) {
    const double d = (rig.neutral.row(v).transpose() - p).squaredNorm();
    if (d < bestD) bestD = d, best = v;
  };
  if (candidates.empty())
    for (int v = 0; v < rig.numVertices(); ++v) consider(v);
  else
    for (int v : candidates) consider(v);
  return best;
}

MapFitResult fitMarkerMap(const Take& take, const Rig& rig, const MapFitOptions& o) {
  // Errors about one landmark start with where it was read; about all of them, with the landmark file.
  const std::string source = !o.landmarkSource.empty() ? o.landmarkSource
                             : !o.landmarks.empty()    ? o.landmarks[0].where.substr(0, o.landmarks[0].where.rfind(':'))
                                                       : std::string();
  auto at = [&](const MapLandmark& l) { return (l.where.empty() ? source : l.where) + ": "; };
  const std::string inSource = source.empty() ? std::string() : source + ": ";
  if (o.landmarks.size() < 3)
    throw Error(inSource + "fit-map needs at least three landmarks (marker,vertex), found " +
                std::to_string(o.landmarks.size()));
  int f = 0;
  if (o.frame >= 0) {
    auto it = std::find(take.frameNumbers.begin(), take.frameNumbers.end(), o.frame);
    if (it == take.frameNumbers.end()) throw Error(take.source + ": there is no frame " + std::to_string(o.frame));
    f = static_cast<int>(it - take.frameNumbers.begin());
  }
  for (int v : o.candidates)
    if (v < 0 || v >= rig.numVertices()) throw Error("a candidate vertex is outside the rig");
  const int nm = take.numMarkers();
  std::vector<int> landmarkOf(nm, -1);
  Eigen::MatrixXd src(o.landmarks.size(), 3), dst(o.landmarks.size(), 3);
  for (size_t k = 0; k < o.landmarks.size(); ++k) {
    const MapLandmark& l = o.landmarks[k];
    const int m = take.markerIndex(l.marker);
    if (m < 0) throw Error(at(l) + "the landmark marker '" + l.marker + "' is not in the take " + take.source);
    const int v = l.vertex;
    if (v < 0 || v >= rig.numVertices())
      throw Error(at(l) + "the landmark vertex " + std::to_string(v) + " of '" + l.marker + "' is outside the rig " +
                  rig.source + " (0.." + std::to_string(rig.numVertices() - 1) + ")");
    if (!take.present(f, m))
      throw Error(at(l) + "the landmark marker '" + l.marker + "' is missing on the chosen frame of " + take.source);
    if (landmarkOf[m] >= 0) throw Error(at(l) + "the landmark marker '" + l.marker + "' is listed twice");
    landmarkOf[m] = v;
    src.row(k) = take.positions[f].row(m);
    dst.row(k) = rig.neutral.row(v);
  }
  // A similarity needs three points off a line on both sides: markers at one spot, or landmark rows naming the same
  // few vertices, would leave the rotation undetermined (and NaN positions to snap).
  auto collinear = [](const Eigen::MatrixXd& points) {
    const Eigen::MatrixXd c = points.rowwise() - points.colwise().mean();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(c);
    return !(svd.singularValues()[1] >= 1e-9 * std::max(1.0, svd.singularValues()[0]));
  };
  if (collinear(src))
    throw Error(inSource + "the landmark markers are (nearly) collinear; choose landmarks spread over the face");
  if (collinear(dst))
    throw Error(inSource +
                "the landmark vertices coincide or are (nearly) collinear on the rig; give each landmark "
                "its own vertex, spread over the face");
  MapFitResult r;
  fitSimilarity(src, dst, r.rotation, r.translation, r.scale);
  auto toRig = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return r.scale * r.rotation * x + r.translation; };
  auto snapAll = [&]() {
    r.map = MarkerMap{};
    r.aligned.assign(nm, Eigen::Vector3d::Constant(std::nan("")));
    r.snapDistance.assign(nm, std::nan(""));
    for (int m = 0; m < nm; ++m) {
      if (!take.present(f, m))
        throw Error(take.source + ": marker '" + take.markerNames[m] + "' is missing on the chosen frame");
      r.aligned[m] = toRig(take.positions[f].row(m).transpose());
      const int v =
          o.keepLandmarkVertices && landmarkOf[m] >= 0 ? landmarkOf[m] : nearestVertex(rig, r.aligned[m], o.candidates);
      r.map.markers.push_back(take.markerNames[m]);
      r.map.vertices.push_back(v);
      r.snapDistance[m] = (rig.neutral.row(v).transpose() - r.aligned[m]).norm();
    }
  };
  snapAll();
  for (int it = 0; it < o.refineIterations; ++it) {
    // Refit on all markers against their snapped vertices (landmarks: their own vertex, repeated to weigh more).
    const int reps = std::max(1, static_cast<int>(std::lround(o.landmarkWeight)));
    std::vector<Eigen::Vector3d> a, b;
    for (int m = 0; m < nm; ++m)
      for (int k = 0; k < (landmarkOf[m] >= 0 ? reps : 1); ++k) {
        a.push_back(take.positions[f].row(m).transpose());
        b.push_back(rig.neutral.row(landmarkOf[m] >= 0 ? landmarkOf[m] : r.map.vertices[m]).transpose());
      }
    Eigen::MatrixXd A(a.size(), 3), B(b.size(), 3);
    for (size_t k = 0; k < a.size(); ++k) A.row(k) = a[k].transpose(), B.row(k) = b[k].transpose();
    fitSimilarity(A, B, r.rotation, r.translation, r.scale);
    snapAll();
  }
  double sq = 0.0;
  for (size_t k = 0; k < o.landmarks.size(); ++k)
    sq += (toRig(src.row(k).transpose()) - dst.row(k).transpose()).squaredNorm();
  r.landmarkRms = std::sqrt(sq / o.landmarks.size());
  return r;
}

std::vector<MapLandmark> readMapLandmarks(const std::string& path, const std::vector<int>& landmarkVertices,
                                          int numVertices) {
  std::istringstream in(readTextFile(path, "landmark list"));
  std::string line;
  int n = 0;
  bool header = false, byLandmark = false;
  std::vector<MapLandmark> out;
  while (std::getline(in, line)) {
    ++n;
    auto f = splitFields(line);
    if ((f.size() == 1 && f[0].empty()) || (!f[0].empty() && f[0][0] == '#')) continue;
    const std::string where = path + ":" + std::to_string(n);
    if (!header) {
      header = true;
      if (f.size() >= 2 && toLower(f[0]) == "marker" && (toLower(f[1]) == "vertex" || toLower(f[1]) == "landmark")) {
        byLandmark = toLower(f[1]) == "landmark";
        continue;
      }
      throw Error(where + ": a landmark list starts with the header 'marker,vertex' or 'marker,landmark'");
    }
    if (f.size() < 2)
      throw Error(where + ": expected 'marker," + std::string(byLandmark ? "landmark" : "vertex") + "'");
    long v;
    if (!parseInt(f[1], v)) throw Error(where + ": '" + f[1] + "' is not an integer");
    if (byLandmark) {
      if (landmarkVertices.empty())
        throw Error(where + ": landmark numbers need the rig's landmark list (--landmark-json)");
      if (v < 0 || v >= static_cast<long>(landmarkVertices.size()))
        throw Error(where + ": landmark " + f[1] + " is not in 0.." + std::to_string(landmarkVertices.size() - 1));
      v = landmarkVertices[v];
    }
    if (v < 0 || v >= numVertices) throw Error(where + ": vertex " + std::to_string(v) + " is outside the rig");
    out.push_back({f[0], static_cast<int>(v), where});
  }
  if (out.empty()) throw Error(path + ": no landmarks");
  return out;
}

std::vector<int> readIctLandmarkVertices(const std::string& jsonPath, int numVertices) {
  const Json j = Json::parseFile(jsonPath);
  const Json* lm = j.isObject() ? j.find("idx_to_landmark_verts") : nullptr;
  if (!lm) throw Error(jsonPath + ": no idx_to_landmark_verts (is this ICT-FaceKit's vertex_indices.json?)");
  std::vector<int> out;
  const int64_t hi = numVertices >= 0 ? static_cast<int64_t>(numVertices) - 1 : std::numeric_limits<int>::max();
  for (const auto& v : lm->asArray(jsonPath + ": idx_to_landmark_verts")) {
    const std::string what = jsonPath + ": idx_to_landmark_verts[" + std::to_string(out.size()) + "]";
    // The range test comes before the cast: 1e20 once overflowed it and the result was blamed on the CSV.
    out.push_back(static_cast<int>(checkedWholeNumber(v.asNumber(what), 0, hi, what + " (a vertex of the rig)")));
  }
  return out;
}

}  // namespace blendmap::core
