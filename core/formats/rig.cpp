#include "core/formats/rig.h"

#include <cmath>

#include "core/util/error.h"

namespace blendmap::core {

int Rig::poseIndex(const std::string& name) const {
  for (int p = 0; p < numPoses(); ++p)
    if (poseNames[p] == name) return p;
  return -1;
}

Eigen::VectorXd Rig::maxDisplacement() const {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(numVertices());
  for (const auto& d : deltas) m = m.cwiseMax(d.rowwise().norm());
  return m;
}

std::vector<int> Rig::movingVertices(double fraction) const {
  const Eigen::VectorXd m = maxDisplacement();
  const double threshold = fraction * (m.size() ? m.maxCoeff() : 0.0);
  std::vector<int> out;
  for (int v = 0; v < m.size(); ++v)
    if (m[v] > threshold) out.push_back(v);
  return out;
}

double Rig::diagonal() const {
  if (neutral.rows() == 0) return 0.0;
  return (neutral.colwise().maxCoeff() - neutral.colwise().minCoeff()).norm();
}

Eigen::MatrixXd Rig::evaluate(const Eigen::VectorXd& weights) const {
  Eigen::MatrixXd out = neutral;
  for (int p = 0; p < numPoses() && p < weights.size(); ++p)
    if (weights[p] != 0.0) out += weights[p] * deltas[p];
  return out;
}

void Rig::validate(const std::string& context) const {
  if (neutral.rows() == 0) throw Error(context + ": the neutral mesh has no vertices");
  if (neutral.cols() != 3) throw Error(context + ": the neutral mesh must be #V by 3");
  if (!neutral.allFinite()) throw Error(context + ": the neutral mesh has NaN or infinite coordinates");
  if (poseNames.size() != deltas.size()) throw Error(context + ": pose names and pose data disagree");
  if (numPoses() < 2)
    throw Error(context + ": a rig needs at least two poses besides the neutral (it has " + std::to_string(numPoses()) +
                ")");
  for (int p = 0; p < numPoses(); ++p) {
    if (deltas[p].rows() != neutral.rows() || deltas[p].cols() != 3)
      throw Error(context + ": pose '" + poseNames[p] + "' has " + std::to_string(deltas[p].rows()) +
                  " vertices but the neutral has " + std::to_string(neutral.rows()));
    if (!deltas[p].allFinite()) throw Error(context + ": pose '" + poseNames[p] + "' has NaN or infinite coordinates");
    for (int q = 0; q < p; ++q)
      if (poseNames[q] == poseNames[p]) throw Error(context + ": two poses are both named '" + poseNames[p] + "'");
  }
  for (int idx : faceIndices)
    if (idx < 0 || idx >= numVertices())
      throw Error(context + ": a face refers to vertex " + std::to_string(idx) + " but the mesh has " +
                  std::to_string(numVertices()) + " vertices");
}

}  // namespace blendmap::core
