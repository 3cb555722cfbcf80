#pragma once
// A deliberately plain implementation of the causal BP retarget (method.md), in double precision throughout: the
// baseline blendmap-bench measures the engine against, and an oracle for the engine's labels in the tests.
//
// Per frame and feature: the patch's present markers, their Gram G = sum D_j^T D_j, b = sum D_j^T r_j and
// c = sum |r_j|^2, every label's closed-form QP (fitPosePair<double>), normalised by |present| sigma^2; the temporal
// term k_t S(t, t'); then forward + backward sweeps over the features in index order, each sending all its messages
// m_ij(t) = min(h(t), k_s + min(A[c], A[d]), 2 k_s + min h) (normalised to min 0) from h = belief - m_ji, until the
// largest change is below the tolerance or the sweep cap is reached; labels = argmin of the beliefs. That is the same
// algorithm and schedule as PatchCostModel + BpSolver, so it reaches the same labels up to float rounding. Data are
// arrays of structs (a label is a struct of its two poses, a message a std::vector<double>), nothing is cached from
// frame to frame except the messages (the warm start), and nothing is vectorised by hand.

#include <Eigen/Core>
#include <vector>

#include "core/formats/rig.h"
#include "core/model/feature_graph.h"
#include "core/model/patch_costs.h"
#include "core/solve/bp_solver.h"

namespace blendmap::core {

struct ReferenceFrame {
  std::vector<int> labels;  ///< per feature, LabelSet numbering
  double energy = 0.0;      ///< method.md's frame energy of `labels` with this solver's (double) unary costs
  int sweeps = 0;           ///< BP sweeps run
};

class ReferenceSolver {
 public:
  /// `featureVertices[i]` is feature i's rig vertex; `graph` the feature graph (patches are i and its neighbours);
  /// `takeSigma2` the take-relative sigma^2 for CostScale::Take (0: the rig's, as PatchCostModel falls back).
  ReferenceSolver(const Rig& rig, const std::vector<int>& featureVertices, const FeatureGraph& graph,
                  const CostOptions& cost = {}, double takeSigma2 = 0.0);

  /// Solves one frame: `displacement` is F by 3 (NaN rows missing), `previous` the last frame's labels or empty.
  /// Messages persist between calls (warm start) unless `bp.warmStart` is off.
  ReferenceFrame solveFrame(const Eigen::MatrixXd& displacement, const std::vector<int>& previous, double ks, double kt,
                            const BpOptions& bp);
  /// The unary costs of one frame (F by L, row-major), as solveFrame computes them.
  std::vector<double> unary(const Eigen::MatrixXd& displacement) const;

 private:
  struct Label {
    int a, b;
  };
  struct Edge {
    int from, to, reverse;
    std::vector<double> message;  ///< L values
  };
  const Rig& rig_;
  std::vector<int> vertices_;
  std::vector<std::vector<int>> patches_;
  std::vector<std::vector<int>> outgoing_;  ///< per feature: its edges
  std::vector<Edge> edges_;
  std::vector<std::pair<int, int>> undirected_;
  std::vector<Label> labels_;
  CostOptions cost_;
  int numPoses_ = 0;
  double sigma2_ = 1.0;
};

}  // namespace blendmap::core
