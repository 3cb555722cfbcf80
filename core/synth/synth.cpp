#include "core/synth/synth.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/mesh/mesh_topology.h"
#include "core/util/error.h"
#include "core/util/random.h"
#include "core/util/text_file.h"

namespace blendmap::core {

std::vector<int> defaultMarkerCandidates(const Rig& rig) {
  const MeshTopology topo = buildMeshTopology(rig);
  const std::vector<int> comp = topo.components();
  std::vector<int> out;
  for (int v : rig.movingVertices())
    if (comp[v] == 0) out.push_back(v);
  return out;
}

std::vector<int> farthestPointSample(const Rig& rig, const std::vector<int>& candidates, int count) {
  if (count <= 0) throw Error("the number of markers must be positive");
  if (candidates.empty()) throw Error("no candidate vertices for markers (does any pose move the mesh?)");
  if (count > static_cast<int>(candidates.size()))
    throw Error("asked for " + std::to_string(count) + " markers but only " + std::to_string(candidates.size()) +
                " candidate vertices move");
  const Eigen::VectorXd motion = rig.maxDisplacement();
  int start = candidates[0];
  for (int v : candidates)
    if (motion[v] > motion[start]) start = v;
  std::vector<double> dist(candidates.size(), std::numeric_limits<double>::infinity());
  std::vector<int> out = {start};
  for (int k = 1; k < count; ++k) {
    const Eigen::RowVector3d last = rig.neutral.row(out.back());
    size_t best = 0;
    for (size_t c = 0; c < candidates.size(); ++c) {
      dist[c] = std::min(dist[c], (rig.neutral.row(candidates[c]) - last).squaredNorm());
      if (dist[c] > dist[best]) best = c;
    }
    out.push_back(candidates[best]);
  }
  return out;
}

std::vector<int> parseVertexRanges(const std::string& text, int numVertices) {
  std::vector<int> out;
  for (const auto& part : splitFields(text, ',')) {
    if (part.empty()) continue;
    long a, b;
    size_t dash = part.find('-', 1);
    if (dash == std::string::npos) {
      if (!parseInt(part, a)) throw Error("'" + part + "' is not a vertex index or range a-b");
      b = a;
    } else if (!parseInt(part.substr(0, dash), a) || !parseInt(part.substr(dash + 1), b)) {
      throw Error("'" + part + "' is not a vertex range a-b");
    }
    if (a < 0 || b >= numVertices || a > b)
      throw Error("vertex range '" + part + "' is outside the rig (0.." + std::to_string(numVertices - 1) + ")");
    for (long v = a; v <= b; ++v) out.push_back(static_cast<int>(v));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

SynthResult synthesize(const Rig& rig, const Eigen::MatrixXd& weights, const SynthOptions& o) {
  if (weights.cols() != rig.numPoses())
    throw Error("internal: the weight curves have " + std::to_string(weights.cols()) + " columns for " +
                std::to_string(rig.numPoses()) + " poses");
  if (weights.rows() == 0) throw Error("the performance has no frames");
  if (!(o.noise >= 0.0) || !std::isfinite(o.noise)) throw Error("--noise must be a non-negative number");
  if (!(o.occlusion >= 0.0 && o.occlusion < 1.0)) throw Error("--occlusion must be in [0, 1)");
  if (!(o.unitScale > 0.0) || !std::isfinite(o.unitScale) || o.unitScale > 1e6)
    throw Error("--unit-scale must be a positive number (10 turns centimetres into millimetres)");
  if (o.leadIn < 1 || o.leadIn > 100000) throw Error("the lead-in must be at least one neutral frame");
  if (!(o.fps > 0.0)) throw Error("the frame rate must be positive");

  SynthResult r;
  std::vector<int> vertices = o.markerVertices;
  if (vertices.empty()) {
    std::vector<int> candidates = o.candidates.empty() ? defaultMarkerCandidates(rig) : o.candidates;
    vertices = farthestPointSample(rig, candidates, o.markers);
  }
  for (int v : vertices)
    if (v < 0 || v >= rig.numVertices()) throw Error("marker vertex " + std::to_string(v) + " is outside the rig");
  const int nm = static_cast<int>(vertices.size());
  const int nf = o.leadIn + static_cast<int>(weights.rows());

  r.curves.setZero(nf, rig.numPoses());
  r.curves.bottomRows(weights.rows()) = weights;
  r.take.source = "synth";
  r.take.fps = o.fps;
  for (int m = 0; m < nm; ++m) {
    char name[32];
    if (o.nameByVertex)
      std::snprintf(name, sizeof name, "v%d", vertices[m]);
    else
      std::snprintf(name, sizeof name, "%s%03d", o.markerPrefix.c_str(), m + 1);
    r.take.markerNames.push_back(name);
    r.map.markers.push_back(name);
    r.map.vertices.push_back(vertices[m]);
  }

  Random rng(o.seed);
  // Smooth head motion: a few incommensurate sinusoids per axis, phases from the seed.
  double phase[6];
  for (double& p : phase) p = rng.uniform(0.0, 6.283185307179586);
  const double size = rig.diagonal();
  const Eigen::Vector3d pivot = rig.neutral.colwise().mean().transpose();
  const Eigen::Vector3d offset =
      o.offset ? Eigen::Vector3d(0.4 * size, -0.8 * size, 1.6 * size) : Eigen::Vector3d::Zero();
  const double deg = 3.14159265358979 / 180.0;

  r.truth.resize(nf);
  r.take.positions.resize(nf);
  for (int f = 0; f < nf; ++f) {
    r.truth[f] = rig.evaluate(r.curves.row(f).transpose());
    Eigen::Isometry3d head = Eigen::Isometry3d::Identity();
    if (o.headMotion) {
      const double t = f / o.fps;
      const double s = o.headMotionScale;
      const double yaw = s * 6.0 * deg * std::sin(0.45 * t + phase[0]) * std::sin(0.13 * t + 0.3);
      const double pitch = s * 4.0 * deg * std::sin(0.7 * t + phase[1]);
      const double roll = s * 2.5 * deg * std::sin(0.31 * t + phase[2]);
      Eigen::Vector3d shift(std::sin(0.5 * t + phase[3]), std::sin(0.37 * t + phase[4]), std::sin(0.23 * t + phase[5]));
      head.translate(pivot + s * 0.05 * size * shift);
      head.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()));
      head.translate(-pivot);
    }
    Eigen::MatrixXd P(nm, 3);
    for (int m = 0; m < nm; ++m) {
      Eigen::Vector3d x = r.truth[f].row(vertices[m]).transpose();
      if (o.noise > 0) {
        // Drawn z, y, x: the order GCC evaluated the three constructor arguments this used to be in (that order is
        // unspecified, clang goes left to right), so a seed gives the same take with every compiler and the worked
        // example's reference outputs stay as they were.
        const double nz = rng.normal(), ny = rng.normal(), nx = rng.normal();
        x += o.noise * Eigen::Vector3d(nx, ny, nz);
      }
      x = head * x;
      P.row(m) = (o.unitScale * (x + offset)).transpose();
      if (o.occlusion > 0 && f > 0 && rng.uniform() < o.occlusion)
        P.row(m).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    r.take.positions[f] = std::move(P);
    r.take.frameNumbers.push_back(f);
  }
  return r;
}

}  // namespace blendmap::core
