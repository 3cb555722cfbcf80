#pragma once
// What solving one frame gives, per solver kind: a std::variant with one alternative per SolverKind (and one for a
// frame not solved yet), so each kind carries exactly what it computes and a reader asks which kind it holds
// (std::get_if, std::visit) instead of testing which optional fields are filled.
//
// Every solved kind also has `pairs`, one pose pair per feature with its two weights: the solution itself for the
// pair solvers (the paper's labels), a display form for the others (Global: each feature's two most contributing
// poses, largest w_p |delta_p(v_i)|, with their global weights; PoseSets: each feature's two heaviest poses,
// dominantPairs). Pair displays (colourings, the inspector, labels.csv for pairs) read FrameSolution::pairs();
// blending, curves and metrics read the kind's own weights (Retargeter::blendFrame, poseCurves).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <variant>

#include "core/blend/blender.h"
#include "core/blend/pose_set_weights.h"
#include "core/math/bounded_qp.h"
#include "core/solve/bp_solver.h"
#include "core/solve/energy.h"
#include "core/util/enum_names.h"

namespace blendmap::core {

enum class SolverKind {
  Independent,  ///< Pighin & Lewis 2006: each feature's best pose set alone
  Bp,           ///< Ma, Fyffe & Debevec 2008: causal loopy BP with spatial and temporal Hamming costs
  Global,       ///< global bounded least squares: one weight in [0, 1] per pose for the whole face (global_solver.h)
  PoseSets,     ///< variant: BP over pruned per-feature lists of 3- or 4-pose sets (pose_set_solver.h)
};
inline constexpr EnumNames<SolverKind, 4> kSolverKindNames{"solver",
                                                           {{{SolverKind::Bp, "bp"},
                                                             {SolverKind::Independent, "independent"},
                                                             {SolverKind::Global, "global"},
                                                             {SolverKind::PoseSets, "sets"}}}};
/// kSolverKindNames.str(kind): "bp", "independent", "global", "sets".
std::string solverName(SolverKind kind);
/// kSolverKindNames.parse(name): throws Error "unknown solver 'x' (use bp, independent, global or sets)".
SolverKind parseSolverKind(const std::string& name);

/// A frame not solved (yet).
struct UnsolvedFrame {};

/// SolverKind::Independent: each feature's cheapest pair on its own.
struct IndependentFrame {
  FeatureWeights pairs;  ///< per feature: the label and its fitted weights
  EnergyTerms energy;    ///< method.md's frame energy of the labels at the solve's k_s and k_t
};

/// SolverKind::Bp: the paper's causal BP.
struct BpFrame {
  FeatureWeights pairs;  ///< per feature: the label and its fitted (or refitted) weights
  EnergyTerms energy;    ///< method.md's frame energy of the labels
  BpFrameStats bp;       ///< sweeps, convergence, messages sent
  /// With SolveParams::certify: a lower bound on the frame's optimal energy (tree_bound.h; NaN when not computed).
  double lowerBound = std::numeric_limits<double>::quiet_NaN();
};

/// SolverKind::Global: one weight per pose for the whole face.
struct GlobalFrame {
  Eigen::VectorXd weights;  ///< P pose weights; the mesh is Rig::evaluate of them
  FeatureWeights pairs;     ///< display form: each feature's two most contributing poses and their global weights
  EnergyTerms energy;       ///< unary: the data term plus the L1 / L2 terms; temporal: the lambda_t term; spatial 0
  BoundedQpStats qp;        ///< active-set iterations and convergence
};

/// SolverKind::PoseSets: a set of k poses per feature.
struct PoseSetFrame {
  PoseSetWeights sets;   ///< k poses and weights per feature
  FeatureWeights pairs;  ///< display form: each feature's two heaviest poses (dominantPairs)
  EnergyTerms energy;    ///< unary: the whole set energy (unary + temporal + spatial as one number)
  BpFrameStats bp;       ///< of the set BP
};

struct FrameSolution : std::variant<UnsolvedFrame, IndependentFrame, BpFrame, GlobalFrame, PoseSetFrame> {
  using variant::variant;
  bool solved() const { return !std::holds_alternative<UnsolvedFrame>(*this); }
  /// The kind that solved the frame. Throws Error for an unsolved frame.
  SolverKind kind() const;
  /// One pose pair per feature (see the header comment); empty for an unsolved frame.
  const FeatureWeights& pairs() const;
  /// The energy the solver reports (zeros for an unsolved frame).
  const EnergyTerms& energy() const;
  /// Iterations the solver ran: BP sweeps (Bp, PoseSets), active-set iterations (Global), 0 (Independent).
  int iterations() const;
  /// Whether the solver converged (Independent: always; unsolved: no).
  bool converged() const;
};

}  // namespace blendmap::core
