#pragma once
// A blendshape rig: a neutral mesh P0 and n-1 expression poses on the same topology (method.md, "Inputs").
//
// Poses are stored as displacements from the neutral (delta_p = P_p - P0), because every cost, every blend and every
// metric works with displacements. Faces are kept as general polygons (OBJ quads and n-gons load as they are) in a
// compressed layout: face f uses faceIndices[faceOffsets[f] .. faceOffsets[f+1]).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/mesh/mesh_defects.h"
#include "core/mesh/mesh_topology.h"

namespace blendmap::core {

struct Rig {
  std::string source;                   ///< where it was loaded from (folder, manifest or "demo")
  std::string neutralName = "neutral";  ///< name of the neutral (its file stem when loaded from OBJs)
  Eigen::MatrixXd neutral;              ///< #V by 3, neutral vertex positions, rig units
  std::vector<std::string> poseNames;   ///< n-1 pose names (the neutral is not a pose here)
  std::vector<Eigen::MatrixXd> deltas;  ///< n-1 matrices, each #V by 3: P_p - P0, rig units
  std::vector<int> faceOffsets{0};      ///< #F+1 offsets into faceIndices
  std::vector<int> faceIndices;         ///< 0-based vertex indices of all polygons, concatenated
  /// Faces the halfedge mesh could not take as they are (core/mesh/polygon_mesh.h), counted by loadRig so the
  /// CLI can say so; they still give their vertices their neighbours.
  MeshDefects meshDefects;
  /// Split vertices (seams, flat shading) merged on load because they coincide in the neutral and every pose
  /// (glTF rigs, rig_weld.h); outputs are on the welded mesh.
  int weldedVertices = 0;

  int numVertices() const { return static_cast<int>(neutral.rows()); }
  /// Number of non-neutral poses (n-1 in method.md's notation).
  int numPoses() const { return static_cast<int>(poseNames.size()); }
  int numFaces() const { return static_cast<int>(faceOffsets.size()) - 1; }
  /// Index of the pose with this exact name, or -1.
  int poseIndex(const std::string& name) const;

  /// Position of vertex v in pose p, rig units.
  Eigen::Vector3d posePosition(int p, int v) const { return neutral.row(v).transpose() + deltas[p].row(v).transpose(); }

  /// Per-vertex largest displacement over all poses, #V, rig units.
  Eigen::VectorXd maxDisplacement() const;
  /// Vertices that some pose moves by more than `fraction` of the largest displacement of any pose (method.md's
  /// "moving vertices", fraction = 0.01). Sorted ascending.
  std::vector<int> movingVertices(double fraction = 0.01) const;
  /// Length of the neutral's bounding box diagonal, rig units (a scale for defaults).
  double diagonal() const;

  /// Evaluates P0 + sum_p w_p delta_p for one set of global weights (size n-1). #V by 3.
  Eigen::MatrixXd evaluate(const Eigen::VectorXd& weights) const;

  /// Throws Error when the rig is inconsistent (sizes, NaN, face indices); `context` prefixes the message.
  void validate(const std::string& context) const;
};

/// Vertex adjacency of the rig's neutral mesh.
inline MeshTopology buildMeshTopology(const Rig& rig) {
  return buildMeshTopology(rig.neutral, rig.faceOffsets, rig.faceIndices);
}

}  // namespace blendmap::core
