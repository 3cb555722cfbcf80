#include "core/export/split_shapes.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/math/bounded_qp.h"
#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {

// Residual of the shapes at their curves against the blended meshes, over the rig's moving vertices.
void measureResidual(const Rig& rig, SplitShapes& s, const std::vector<Eigen::MatrixXd>& meshes) {
  s.residualRms = s.residualMax = 0.0;
  if (meshes.empty()) return;
  const std::vector<int> moving = rig.movingVertices();
  Eigen::MatrixXd y;
  double sum = 0.0;
  for (size_t f = 0; f < meshes.size(); ++f) {
    y = rig.neutral;
    for (size_t k = 0; k < s.shapes.size(); ++k) {
      const double c = s.curves(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(k));
      if (c == 0.0) continue;
      const SplitShape& shape = s.shapes[k];
      for (size_t j = 0; j < shape.vertices.size(); ++j)
        y.row(shape.vertices[j]) += c * shape.deltas.row(static_cast<Eigen::Index>(j));
    }
    for (int v : moving) {
      const double d2 = (y.row(v) - meshes[f].row(v)).squaredNorm();
      sum += d2;
      s.residualMax = std::max(s.residualMax, std::sqrt(d2));
    }
  }
  const double samples = static_cast<double>(meshes.size()) * static_cast<double>(moving.size());
  s.residualRms = samples > 0 ? std::sqrt(sum / samples) : 0.0;
}

void checkMeshes(const Rig& rig, const FeatureLabels& labels, const std::vector<Eigen::MatrixXd>& meshes) {
  if (!meshes.empty() && static_cast<int>(meshes.size()) != labels.numFrames())
    throw Error("split shapes: " + std::to_string(meshes.size()) + " blended meshes for " +
                std::to_string(labels.numFrames()) + " frames of labels (files of different runs?)");
  for (const Eigen::MatrixXd& m : meshes)
    if (m.rows() != rig.numVertices() || m.cols() != 3)
      throw Error("split shapes: a blended mesh of " + std::to_string(m.rows()) + " points for a rig of " +
                  std::to_string(rig.numVertices()) + " vertices");
}

// The poses each group of features uses anywhere in the take (a weight above 0 in some frame), ascending.
std::vector<std::vector<int>> usedPoses(const FeatureLabels& labels, const std::vector<int>& groupOf, int groups,
                                        int numPoses) {
  std::vector<std::vector<char>> used(groups, std::vector<char>(numPoses, 0));
  for (int f = 0; f < labels.numFrames(); ++f)
    for (int i = 0; i < labels.numFeatures(); ++i)
      for (int q = 0; q < labels.slots; ++q)
        if (labels.weight(f, i, q) > 0.0f) used[groupOf[i]][labels.pose(f, i, q)] = 1;
  std::vector<std::vector<int>> out(groups);
  for (int g = 0; g < groups; ++g)
    for (int p = 0; p < numPoses; ++p)
      if (used[g][p]) out[g].push_back(p);
  return out;
}

// Shapes S_{g,p}(v) = (sum_{i in g} phi_i(v)) delta_p(v) for every group g and pose p it uses; `shapeOf[g * P + p]`
// gets the shape's index (shapes that move no vertex are dropped: -1).
std::vector<SplitShape> groupShapes(const Rig& rig, const Blender& blender, const std::vector<int>& groupOf,
                                    const std::vector<std::vector<int>>& poses,
                                    const std::vector<std::string>& groupNames, std::vector<int>& shapeOf) {
  const int np = rig.numPoses(), groups = static_cast<int>(poses.size());
  std::vector<int> candidate(static_cast<size_t>(groups) * np, -1);
  std::vector<std::vector<int>> verts;
  std::vector<std::vector<double>> values;
  std::vector<std::pair<int, int>> who;  // (group, pose)
  for (int g = 0; g < groups; ++g)
    for (int p : poses[g]) {
      candidate[static_cast<size_t>(g) * np + p] = static_cast<int>(who.size());
      who.emplace_back(g, p);
    }
  verts.resize(who.size());
  values.resize(who.size());
  std::vector<double> share(groups, 0.0);
  std::vector<int> touched;
  for (int v = 0; v < rig.numVertices(); ++v) {
    touched.clear();
    blender.forEachWeight(v, [&](int i, float phi) {
      const int g = groupOf[i];
      if (share[g] == 0.0) touched.push_back(g);
      share[g] += phi;
    });
    for (int g : touched) {
      const double phi = share[g];
      share[g] = 0.0;
      if (phi <= 0.0) continue;
      for (int p : poses[g]) {
        const auto d = rig.deltas[p].row(v);
        if (d.isZero(0.0)) continue;
        const int k = candidate[static_cast<size_t>(g) * np + p];
        verts[k].push_back(v);
        for (int a = 0; a < 3; ++a) values[k].push_back(phi * d(a));
      }
    }
  }
  shapeOf.assign(candidate.size(), -1);
  std::vector<SplitShape> shapes;
  for (size_t k = 0; k < who.size(); ++k) {
    if (verts[k].empty()) continue;
    const auto [g, p] = who[k];
    SplitShape s;
    s.name = rig.poseNames[p] + "@" + groupNames[g];
    s.pose = p;
    s.vertices = std::move(verts[k]);
    s.deltas = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        values[k].data(), static_cast<Eigen::Index>(s.vertices.size()), 3);
    shapeOf[static_cast<size_t>(g) * np + p] = static_cast<int>(shapes.size());
    shapes.push_back(std::move(s));
  }
  return shapes;
}

}  // namespace

SplitSpec parseSplitSpec(const std::string& text) {
  SplitSpec s;
  if (text == "features") return s;
  if (text == "regions") {
    s.regions = true;
    return s;
  }
  long k = 0;
  if (text.rfind("regions:", 0) == 0 && parseInt(text.substr(8), k) && k >= 1 && k <= 10000) {
    s.regions = true;
    s.numRegions = static_cast<int>(k);
    return s;
  }
  throw Error("--split '" + text +
              "': use features (one shape per feature and pose, exact) or regions[:K] (K "
              "regions of features, default 12, weights re-fitted)");
}

SplitShapes splitByFeatures(const Rig& rig, const Blender& blender, const FeatureLabels& labels,
                            const std::vector<Eigen::MatrixXd>& meshes, int maxShapes) {
  checkMeshes(rig, labels, meshes);
  const int nf = labels.numFeatures(), np = rig.numPoses();
  std::vector<int> self(nf);
  for (int i = 0; i < nf; ++i) self[i] = i;
  const std::vector<std::vector<int>> poses = usedPoses(labels, self, nf, np);
  size_t total = 0;
  for (const auto& p : poses) total += p.size();
  if (total > static_cast<size_t>(maxShapes))
    throw Error("--split features would make " + std::to_string(total) + " shapes (" + std::to_string(nf) +
                " features); more than " + std::to_string(maxShapes) +
                " is more than a DCC handles: use --split "
                "regions:K");
  SplitShapes out;
  out.kind = "features";
  std::vector<int> shapeOf;
  out.shapes = groupShapes(rig, blender, self, poses, labels.markers, shapeOf);
  out.curves.setZero(labels.numFrames(), static_cast<Eigen::Index>(out.shapes.size()));
  for (int f = 0; f < labels.numFrames(); ++f)
    for (int i = 0; i < nf; ++i)
      for (int q = 0; q < labels.slots; ++q) {
        const int k = shapeOf[static_cast<size_t>(i) * np + labels.pose(f, i, q)];
        if (k >= 0) out.curves(f, k) += labels.weight(f, i, q);
      }
  measureResidual(rig, out, meshes);
  return out;
}

std::vector<std::vector<int>> featureRegions(const FeatureGraph& graph, const Eigen::MatrixXd& positions,
                                             int numRegions) {
  const int n = static_cast<int>(positions.rows());
  if (n == 0) return {};
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n, inf);
  std::vector<int> region(n, -1);
  using Item = std::pair<double, int>;
  // Multi-source Dijkstra grown one seed at a time: each feature keeps its nearest seed along graph edges.
  auto grow = [&](int seed, int r) {
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist[seed] = 0.0;
    region[seed] = r;
    queue.emplace(0.0, seed);
    while (!queue.empty()) {
      const auto [d, i] = queue.top();
      queue.pop();
      if (d > dist[i]) continue;
      for (int j : graph.neighbours[i]) {
        const double dj = d + (positions.row(i) - positions.row(j)).norm();
        if (dj < dist[j]) {
          dist[j] = dj;
          region[j] = r;
          queue.emplace(dj, j);
        }
      }
    }
  };
  // First seed: the feature nearest the centroid; then the feature farthest from every seed (unreached parts of the
  // graph first), until K seeds and every feature reached.
  const Eigen::RowVector3d centroid = positions.colwise().mean();
  int first = 0;
  for (int i = 1; i < n; ++i)
    if ((positions.row(i) - centroid).squaredNorm() < (positions.row(first) - centroid).squaredNorm()) first = i;
  int regions = 0;
  grow(first, regions++);
  while (true) {
    int far = -1;
    for (int i = 0; i < n; ++i)
      if (far < 0 || dist[i] > dist[far]) far = i;
    if (dist[far] == 0.0 || (regions >= numRegions && std::isfinite(dist[far]))) break;
    grow(far, regions++);
  }
  std::vector<std::vector<int>> out(regions);
  for (int i = 0; i < n; ++i) out[region[i]].push_back(i);
  return out;
}

SplitShapes splitByRegions(const Rig& rig, const Blender& blender, const FeatureGraph& graph,
                           const FeatureLabels& labels, const std::vector<Eigen::MatrixXd>& meshes, int numRegions) {
  if (meshes.empty()) throw Error("internal: --split regions re-fits to the blended meshes; none given");
  checkMeshes(rig, labels, meshes);
  const int nf = labels.numFeatures(), np = rig.numPoses();
  Eigen::MatrixXd positions(nf, 3);
  for (int i = 0; i < nf; ++i) positions.row(i) = rig.neutral.row(labels.vertices[i]);
  SplitShapes out;
  out.regions = featureRegions(graph, positions, numRegions);
  const int nr = static_cast<int>(out.regions.size());
  out.kind = "regions:" + std::to_string(nr);
  std::vector<int> regionOf(nf);
  std::vector<std::string> names(nr);
  for (int r = 0; r < nr; ++r) {
    names[r] = "region" + std::to_string(r + 1);
    for (int i : out.regions[r]) regionOf[i] = r;
  }
  std::vector<int> shapeOf;
  out.shapes = groupShapes(rig, blender, regionOf, usedPoses(labels, regionOf, nr, np), names, shapeOf);
  const int ns = static_cast<int>(out.shapes.size());

  // A: 3#moving by S, the shapes at the moving vertices; H = A^T A once, g = A^T r per frame.
  const std::vector<int> moving = rig.movingVertices();
  std::vector<int> row(rig.numVertices(), -1);
  for (size_t k = 0; k < moving.size(); ++k) row[moving[k]] = static_cast<int>(k);
  std::vector<Eigen::Triplet<double>> entries;
  for (int s = 0; s < ns; ++s) {
    const SplitShape& shape = out.shapes[s];
    for (size_t j = 0; j < shape.vertices.size(); ++j)
      if (const int m = row[shape.vertices[j]]; m >= 0)
        for (int a = 0; a < 3; ++a) entries.emplace_back(3 * m + a, s, shape.deltas(static_cast<Eigen::Index>(j), a));
  }
  Eigen::SparseMatrix<double> A(3 * static_cast<Eigen::Index>(moving.size()), ns);
  A.setFromTriplets(entries.begin(), entries.end());
  const Eigen::MatrixXd H = Eigen::MatrixXd(A.transpose() * A);
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(ns), hi = Eigen::VectorXd::Ones(ns);
  out.curves.setZero(labels.numFrames(), ns);
  Eigen::VectorXd r(A.rows()), c;
  for (int f = 0; f < labels.numFrames(); ++f) {
    for (size_t k = 0; k < moving.size(); ++k)
      r.segment<3>(3 * static_cast<Eigen::Index>(k)) =
          (meshes[f].row(moving[k]) - rig.neutral.row(moving[k])).transpose();
    const Eigen::VectorXd g = A.transpose() * r;
    solveBoundedQp(H, g, lo, hi, c);  // warm-started by the previous frame
    out.curves.row(f) = c.transpose();
  }
  measureResidual(rig, out, meshes);
  return out;
}

}  // namespace blendmap::core
