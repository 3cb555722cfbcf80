#pragma once
// The stateful retargeting engine: everything between an aligned take and per-frame pose sets and weights.
//
// The Retargeter shares ownership of its rig and take (std::shared_ptr<const ...>), so several Retargeters of one
// take (the studio rebuilds one after each marker-map edit) hold one copy of them. Construction does the work that
// every solver kind needs and that does not depend on k_s, k_t or the solver: alignment, mesh topology, feature
// graph, patches and Gram matrices, blending weights. What only one solver kind needs (the global solver's pose
// matrices, the pose-set solver and blender, the blend refit) is built when that kind is first used, and a BP
// solver only for BP solves. Per-frame projections and unary costs are computed on first use (or all at once by
// `precompute`, on several threads) and cached (unary_cache.h), so a change of k_s, k_t, the iteration cap or
// damping re-runs only the solve (the studio relies on this). A one-call entry point for scripts is
// runRetargetJob() in pipeline/pipeline.h.

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/align/alignment.h"
#include "core/blend/blender.h"
#include "core/blend/pose_set_blender.h"
#include "core/blend/pose_set_weights.h"
#include "core/formats/rig.h"
#include "core/formats/take.h"
#include "core/mesh/mesh_topology.h"
#include "core/model/feature_graph.h"
#include "core/model/label_constraints.h"
#include "core/model/patch_costs.h"
#include "core/retarget/blend_refit.h"
#include "core/retarget/frame_solution.h"
#include "core/retarget/global_regularisation.h"
#include "core/retarget/global_solver.h"
#include "core/retarget/pose_set_solver.h"
#include "core/retarget/unary_cache.h"
#include "core/solve/bp_solver.h"
#include "core/solve/tree_bound.h"
#include "core/solve/visitor.h"
#include "core/util/lazy.h"

namespace blendmap::core {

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
  /// How GlobalRegularisation::Auto cross-validates l1 and l2 (folds, frames, grid; its threads are `threads`).
  GlobalRegularisationOptions globalRegularisation;
  /// Threads for `precompute` (over frames) and for one frame's unary costs on large feature sets (0 = hardware
  /// concurrency).
  int threads = 0;
};

/// How a take's frames are solved (SolveParams::schedule).
enum class Schedule { Causal, Take };
inline constexpr EnumNames<Schedule, 2> kScheduleNames{"schedule",
                                                       {{{Schedule::Causal, "causal"}, {Schedule::Take, "take"}}}};

/// What may change between solves.
struct SolveParams {
  SolverKind solver = SolverKind::Bp;
  double ks = 0.1;            ///< spatial smoothness weight k_s (normalised cost units)
  double kt = 0.1;            ///< temporal smoothness weight k_t
  BpOptions bp;               ///< sweeps, tolerance, damping, warm start
  GlobalSolveOptions global;  ///< SolverKind::Global: temporal weight, regularisation, bounds, active-pose threshold
  PoseSetOptions sets;        ///< SolverKind::PoseSets: set size, candidates, weight domain
  BlendRefitOptions refit;    ///< any local solver: re-solve the chosen sets' weights so the blend fits (off)
  /// SolverKind::Bp: also compute a lower bound on each frame's optimum (tree_bound.h), a certificate of how far
  /// BP's energy can be from optimal. Costs ~10-50x the BP solve on 100 markers; off by default.
  bool certify = false;
  LowerBoundOptions bound;  ///< its subgradient iterations and stopping gap
  /// SolverKind::Bp: Causal = the paper's frame-by-frame solve (each frame sees only the previous one); Take = the
  /// whole take's energy (temporal terms to both neighbouring frames) lowered after the causal solve by block
  /// coordinate descent over frames (see Retargeter::solve).
  Schedule schedule = Schedule::Causal;
  /// Schedule::Take: passes over the frames (alternately backward and forward) after the causal solve.
  int takePasses = 4;
  /// Artist constraints (label_constraints.h): labels they rule out cost +infinity. Pair solvers (bp, independent)
  /// only; null = none.
  std::shared_ptr<const LabelConstraints> constraints;
};

struct TakeSolution {
  SolveParams params;
  std::vector<FrameSolution> frames;
  double unaryMs = 0.0;  ///< time spent computing unaries during this solve (cache misses), milliseconds
  double solveMs = 0.0;  ///< time spent in the solver (BP or argmin, plus weights), milliseconds
  /// SolverKind::Global with GlobalRegularisation::Auto: the cross-validation that chose params.global.l1 and l2
  /// (which solve() fills in); null otherwise. Its time is not in solveMs.
  std::shared_ptr<const GlobalRegularisationResult> globalRegularisation;
  int numSolved() const;
};

class Retargeter {
 public:
  /// `markerVertices[m]` is the rig vertex of take marker m. Throws Error for a null rig or take.
  Retargeter(std::shared_ptr<const Rig> rig, std::shared_ptr<const Take> take, std::vector<int> markerVertices,
             const RetargetSetup& setup = {});
  Retargeter(const Retargeter&) = delete;
  Retargeter& operator=(const Retargeter&) = delete;

  const Rig& rig() const { return *rig_; }
  const Take& take() const { return *take_; }
  /// The shared rig and take, for another Retargeter of the same take.
  const std::shared_ptr<const Rig>& sharedRig() const { return rig_; }
  const std::shared_ptr<const Take>& sharedTake() const { return take_; }
  const RetargetSetup& setup() const { return setup_; }
  int numFrames() const { return take_->numFrames(); }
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
  /// The take-relative sigma^2 of the features (cost_scale.h, squared rig units), whether or not it is in use.
  double takeSigma2() const { return takeSigma2_; }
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
  /// Solves one frame given the previous frame's solution (null or unsolved for none), with `bp` holding warm
  /// messages for SolverKind::Bp (null: a cold solver for this call). The global solve under
  /// GlobalRegularisation::Auto uses globalRegularisation()'s choice (cross-validated on first use).
  FrameSolution solveFrame(int frame, const FrameSolution* previous, const SolveParams& params, BpSolver* bp,
                           SolveVisitor* visitor = nullptr);
  /// Solves the whole take causally, frame by frame. `out.frames[f]` is complete before visitor->frame(f) is
  /// called, so a caller may read finished frames from its visitor. Throws Cancelled if the visitor says stop
  /// (also during the global solve's cross-validation, which asks visitor->sweep(-1, ...)).
  void solve(const SolveParams& params, TakeSolution& out, SolveVisitor* visitor = nullptr);
  TakeSolution solve(const SolveParams& params, SolveVisitor* visitor = nullptr);
  /// The whole take's energy of a solution: sum over frames of unary + k_s spatial, plus k_t times the label changes
  /// between consecutive frames, each counted once (method.md's causal frame energies summed). Pair solvers only
  /// (NaN otherwise).
  double takeEnergy(const TakeSolution& solution);

  /// The blended mesh of one solved frame (#V by 3).
  Eigen::MatrixXd blendFrame(const FrameSolution& frame) const;
  void blendFrame(const FrameSolution& frame, Eigen::MatrixXd& out) const;
  /// Each pose's weight for one solved frame (P): the global weights, or the blended W_p averaged over the moving
  /// vertices (Blender::meanPoseWeights) for local solvers: the studio's per-frame statistics. curves.csv holds the
  /// rig curves instead (pipeline/evaluation.h, pipeline/rig_curve_fit.h).
  Eigen::VectorXd poseCurves(const FrameSolution& frame) const;
  /// The per-kind state, each built on first use (thread-safe): the global solver over this Retargeter's features,
  /// the pose-set solver, the pose-set blender (pose sets, and pairs under a non-default RetargetSetup::poseBlend),
  /// the blend refit.
  const GlobalSolver& globalSolver() const;
  const PoseSetSolver& poseSetSolver() const;
  const PoseSetBlender& poseSetBlender() const;
  const BlendRefit& blendRefit() const;
  /// Whether the state only `kind` needs has been built yet (Global: the global solver; PoseSets: the pose-set
  /// solver). Independent and BP need none beyond what every kind shares.
  bool solverStateBuilt(SolverKind kind) const;
  /// The cross-validated l1 and l2 for the global solve with `options`' temporal term and bounds (its mode, l1 and
  /// l2 are ignored), over this Retargeter's features and setup.globalRegularisation: computed on first use for
  /// each distinct temporal term and bounds and cached (thread-safe; a cancelled run stores nothing).
  std::shared_ptr<const GlobalRegularisationResult> globalRegularisation(const GlobalSolveOptions& options,
                                                                         SolveVisitor* visitor = nullptr) const;
  /// `options` with l1 and l2 as the solve uses them: Auto's cross-validated choice (mode becomes Manual), Off's 0.
  GlobalSolveOptions resolveGlobalOptions(const GlobalSolveOptions& options, SolveVisitor* visitor = nullptr) const;

 private:
  /// The pose pairs' weights fitted to the frame's costs (held from `previous` where the patch saw nothing).
  void fitPairWeights(const FrameCosts& costs, const FrameSolution* previous, FeatureWeights& pairs) const;
  /// BP or independent labels, their weights and energy.
  /// The frame's unary costs with the constraints applied: `costs.unary` itself when none touch the frame, else a
  /// copy in `scratch` with ruled-out labels at +infinity.
  const float* constrainedUnary(int frame, const FrameCosts& costs, const SolveParams& params,
                                std::vector<float>& scratch) const;
  /// Schedule::Take's passes over a causal pair solution (see solve()).
  void refineTake(const SolveParams& params, TakeSolution& out, SolveVisitor* visitor);
  FrameSolution solvePairFrame(int frame, const FrameSolution* previous, const SolveParams& params, BpSolver* bp,
                               SolveVisitor* visitor);
  FrameSolution solveGlobalFrame(int frame, const FrameSolution* previous, const SolveParams& params) const;
  FrameSolution solvePoseSetFrame(int frame, const FrameSolution* previous, const SolveParams& params,
                                  SolveVisitor* visitor);
  std::shared_ptr<const FrameCosts> frameCosts(int frame, int threads);
  int threadCount() const;

  std::shared_ptr<const Rig> rig_;
  std::shared_ptr<const Take> take_;
  RetargetSetup setup_;
  std::vector<int> markerVertices_;
  std::vector<int> featureMarkers_;
  std::vector<int> featureVertices_;
  Alignment alignment_;
  MeshTopology topology_;
  FeatureGraph graph_;
  double takeSigma2_ = 0.0;
  std::unique_ptr<PatchCostModel> costs_;
  std::unique_ptr<Blender> blender_;
  std::vector<int> movingVertices_;  ///< Rig::movingVertices(), for pose curves
  UnaryCache cache_;
  Lazy<GlobalSolver> global_;
  Lazy<PoseSetSolver> poseSets_;
  Lazy<PoseSetBlender> setBlender_;
  Lazy<BlendRefit> refit_;
  Lazy<TreeBound> treeBound_;  ///< SolveParams::certify's spanning-forest cover of the graph
  struct CachedRegularisation {
    double temporal, lower, upper;
    std::shared_ptr<const GlobalRegularisationResult> result;
  };
  mutable std::mutex regularisationMutex_;  ///< guards regularisations_ (held while one is computed)
  mutable std::vector<CachedRegularisation> regularisations_;
};

}  // namespace blendmap::core
