#pragma once
// The stateful retargeting engine: everything between an aligned take and per-frame pose sets and weights.
//
// Construction does the work that does not depend on k_s, k_t or the solver: alignment, mesh topology, feature graph,
// patches and Gram matrices, blending weights. Per-frame projections and unary costs are computed on first use
// (or all at once by `precompute`, on several threads) and cached, so a change of k_s, k_t, the iteration cap or
// damping re-runs only the solve (the studio relies on this). A one-call entry point for scripts is retarget() in
// pipeline/pipeline.h.

#include <Eigen/Core>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/align/alignment.h"
#include "core/blend/blender.h"
#include "core/blend/pose_set_weights.h"
#include "core/formats/rig.h"
#include "core/formats/take.h"
#include "core/mesh/mesh_topology.h"
#include "core/model/feature_graph.h"
#include "core/model/patch_costs.h"
#include "core/retarget/blend_refit.h"
#include "core/retarget/global_solver.h"
#include "core/retarget/pose_set_solver.h"
#include "core/solve/bp_solver.h"
#include "core/solve/energy.h"
#include "core/solve/visitor.h"

namespace blendmap::core {

enum class SolverKind {
  Independent,  ///< Pighin & Lewis 2006: each feature's best pose set alone
  Bp,           ///< Ma, Fyffe & Debevec 2008: causal loopy BP with spatial and temporal Hamming costs
  Global,       ///< global bounded least squares: one weight in [0, 1] per pose for the whole face (global_solver.h)
  PoseSets,     ///< variant: BP over pruned per-feature lists of 3- or 4-pose sets (pose_set_solver.h)
};
std::string solverName(SolverKind kind);
SolverKind parseSolverKind(const std::string& name);

/// What is fixed when a Retargeter is built.
struct RetargetSetup {
  AlignmentOptions alignment;     ///< neutral frame, stable markers, displacement reference
  FeatureGraphOptions graph;      ///< how features are connected
  CostOptions cost;               ///< normalisation and weight domain
  BlendOptions blend;             ///< how feature weights spread over the mesh
  PoseSetBlendOptions poseBlend;  ///< variants of the blend (per-pose normalisation, consensus off the surface)
  /// Take markers that are not features (held out for validation); they are still aligned and measured.
  std::vector<int> excludedMarkers;
  /// Upper bound on memory for cached unary costs (FrameCosts::bytes per frame: ICT-FaceKit with 100 markers 0.66 MB,
  /// dense 9,409 features 68 MB). Past it the least recently used frames are evicted (and recomputed when needed);
  /// a frame larger than the cap is not cached (only the last such frame is kept, so a solve does not compute it
  /// twice).
  size_t unaryCacheBytes = size_t(2) << 30;
  /// Threads for `precompute` (over frames) and for one frame's unary costs on large feature sets (0 = hardware
  /// concurrency).
  int threads = 0;
};

/// What may change between solves.
struct SolveParams {
  SolverKind solver = SolverKind::Bp;
  double ks = 0.1;            ///< spatial smoothness weight k_s (normalised cost units)
  double kt = 0.1;            ///< temporal smoothness weight k_t
  BpOptions bp;               ///< sweeps, tolerance, damping, warm start
  GlobalSolveOptions global;  ///< SolverKind::Global: temporal weight, bounds, active-pose threshold
  PoseSetOptions sets;        ///< SolverKind::PoseSets: set size, candidates, weight domain
  BlendRefitOptions refit;    ///< any local solver: re-solve the chosen sets' weights so the blend fits (off)
};

/// One frame's result: labels and weights per feature, the energy reached and BP statistics.
///
/// SolverKind::Global fills `globalWeights` (one weight per pose for the whole face; the mesh is Rig::evaluate of
/// it). So that displays of pose pairs keep working, its `weights` then hold each feature's two most contributing
/// poses (largest w_p |delta_p(v_i)|) and their global weights; blending, curves and metrics use `globalWeights`.
/// For Global, `stats.sweeps` counts active-set iterations and `energy` holds the data term (unary) and lambda_t
/// term (temporal).
///
/// SolverKind::PoseSets fills `sets` (k poses per feature); `weights` then hold each feature's two heaviest poses
/// (dominantPairs) for displays, and blending, curves and metrics use `sets`.
struct FrameSolution {
  FeatureWeights weights;
  Eigen::VectorXd globalWeights;  ///< P weights (SolverKind::Global), empty otherwise
  PoseSetWeights sets;            ///< pose sets of k poses (SolverKind::PoseSets), empty otherwise
  EnergyTerms energy;
  BpFrameStats stats;
  bool solved = false;
};

struct TakeSolution {
  SolveParams params;
  std::vector<FrameSolution> frames;
  double unaryMs = 0.0;  ///< time spent computing unaries during this solve (cache misses), milliseconds
  double solveMs = 0.0;  ///< time spent in the solver (BP or argmin, plus weights), milliseconds
  int numSolved() const;
};

/// A cached frame: the projection of its targets and the unary costs (F by L, row-major).
struct FrameCosts {
  FrameProjection projection;
  std::vector<float> unary;
  size_t bytes() const;
};

class Retargeter {
 public:
  /// `markerVertices[m]` is the rig vertex of take marker m. The rig and take must outlive the Retargeter.
  Retargeter(const Rig& rig, const Take& take, std::vector<int> markerVertices, const RetargetSetup& setup = {});

  const Rig& rig() const { return rig_; }
  const Take& take() const { return take_; }
  const RetargetSetup& setup() const { return setup_; }
  int numFrames() const { return take_.numFrames(); }
  int numFeatures() const { return static_cast<int>(featureMarkers_.size()); }
  /// Take marker index of each feature.
  const std::vector<int>& featureMarkers() const { return featureMarkers_; }
  /// Rig vertex of each feature.
  const std::vector<int>& featureVertices() const { return featureVertices_; }
  /// Rig vertex of each take marker (features and held-out markers alike).
  const std::vector<int>& markerVertices() const { return markerVertices_; }
  const Alignment& alignment() const { return alignment_; }
  const MeshTopology& topology() const { return topology_; }
  const FeatureGraph& graph() const { return graph_; }
  const PatchCostModel& costs() const { return *costs_; }
  const LabelSet& labels() const { return costs_->labels(); }
  const Blender& blender() const { return *blender_; }

  /// Target displacements of the features in one frame (F by 3, NaN = missing).
  Eigen::MatrixXd featureDisplacements(int frame) const;
  /// Target marker positions in rig space, P0(v) + r, for all take markers (#M by 3, NaN = missing).
  Eigen::MatrixXd targetPositions(int frame) const;

  /// The frame's projection and unary costs, computed on first use (over `setup.threads` threads when there are
  /// kAutoThreadFeatures features or more, as BP does) and cached; a cached frame becomes the most recently used.
  /// Thread-safe.
  std::shared_ptr<const FrameCosts> frameCosts(int frame);
  /// Whether a frame's costs are in the cache now.
  bool isCached(int frame) const;
  /// Frames evicted from the cache so far.
  long cacheEvictions() const;
  /// Computes every frame's costs on `setup.threads` threads (until the cache cap). Throws Cancelled via visitor.
  void precompute(SolveVisitor* visitor = nullptr);
  /// Total milliseconds spent computing unaries so far, and how many frames that covered.
  double unaryMsTotal() const;
  int unaryFramesComputed() const;
  size_t cachedBytes() const;

  /// A BP solver over this Retargeter's graph (its messages are the warm-start state).
  std::unique_ptr<BpSolver> makeBpSolver(const BpOptions& options) const;
  /// Solves one frame given the previous frame's labels (empty for none), with `bp` holding warm messages.
  FrameSolution solveFrame(int frame, const FrameSolution* previous, const SolveParams& params, BpSolver* bp,
                           SolveVisitor* visitor = nullptr);
  /// Solves the whole take causally, frame by frame. `out.frames[f]` is complete before visitor->frame(f) is
  /// called, so a caller may read finished frames from its visitor. Throws Cancelled if the visitor says stop.
  void solve(const SolveParams& params, TakeSolution& out, SolveVisitor* visitor = nullptr);
  TakeSolution solve(const SolveParams& params, SolveVisitor* visitor = nullptr);

  /// The blended mesh of one solved frame (#V by 3).
  Eigen::MatrixXd blendFrame(const FrameSolution& frame) const;
  void blendFrame(const FrameSolution& frame, Eigen::MatrixXd& out) const;
  /// Each pose's weight for one solved frame (P): the global weights, or the blended W_p averaged over the moving
  /// vertices (Blender::meanPoseWeights) for local solvers. What curves.csv holds.
  Eigen::VectorXd poseCurves(const FrameSolution& frame) const;
  /// The global solver over this Retargeter's features.
  const GlobalSolver& globalSolver() const { return *global_; }
  const PoseSetSolver& poseSetSolver() const { return *poseSets_; }
  const BlendRefit& blendRefit() const { return *refit_; }
  const PoseSetBlender& poseSetBlender() const { return *setBlender_; }

 private:
  void computeWeights(int frame, const FrameCosts& costs, const FrameSolution* previous, FrameSolution& out) const;
  FrameSolution solveGlobalFrame(int frame, const FrameSolution* previous, const SolveParams& params) const;
  FrameSolution solvePoseSetFrame(int frame, const FrameSolution* previous, const SolveParams& params,
                                  SolveVisitor* visitor);
  const Rig& rig_;
  const Take& take_;
  RetargetSetup setup_;
  std::vector<int> markerVertices_;
  std::vector<int> featureMarkers_;
  std::vector<int> featureVertices_;
  Alignment alignment_;
  MeshTopology topology_;
  FeatureGraph graph_;
  std::unique_ptr<PatchCostModel> costs_;
  std::unique_ptr<Blender> blender_;
  std::unique_ptr<GlobalSolver> global_;
  std::unique_ptr<PoseSetSolver> poseSets_;
  std::vector<int> movingVertices_;  ///< Rig::movingVertices(), for pose curves
  std::unique_ptr<PoseSetBlender> setBlender_;
  std::unique_ptr<BlendRefit> refit_;

  std::shared_ptr<const FrameCosts> frameCosts(int frame, int threads);
  int threadCount() const;
  mutable std::mutex cacheMutex_;
  std::vector<std::shared_ptr<const FrameCosts>> cache_;
  std::list<int> lru_;                           ///< cached frames, most recently used first
  std::vector<std::list<int>::iterator> lruAt_;  ///< per frame: its place in lru_ (valid while cached)
  std::shared_ptr<const FrameCosts> oversized_;  ///< the last frame too large for the cap, and its index
  int oversizedFrame_ = -1;
  std::vector<std::vector<float>> spareUnary_;  ///< unary buffers of evicted frames, reused by the next frames
  void recycle(std::shared_ptr<const FrameCosts>& costs);  ///< drops a cache entry, keeping its buffer if unshared
  long evictions_ = 0;
  size_t cachedBytes_ = 0;
  double unaryMs_ = 0.0;
  int unaryFrames_ = 0;
};

}  // namespace blendmap::core
