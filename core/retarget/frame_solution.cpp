#include "core/retarget/frame_solution.h"

#include "core/util/error.h"
#include "core/util/overloaded.h"

namespace blendmap::core {

std::string solverName(SolverKind kind) {
  return kSolverKindNames.str(kind);
}

SolverKind parseSolverKind(const std::string& name) {
  return kSolverKindNames.parse(name);
}

SolverKind FrameSolution::kind() const {
  return std::visit(
      Overloaded{
          [](const UnsolvedFrame&) -> SolverKind { throw Error("internal: the solver kind of an unsolved frame"); },
          [](const IndependentFrame&) { return SolverKind::Independent; },
          [](const BpFrame&) { return SolverKind::Bp; }, [](const GlobalFrame&) { return SolverKind::Global; },
          [](const PoseSetFrame&) { return SolverKind::PoseSets; }},
      static_cast<const variant&>(*this));
}

const FeatureWeights& FrameSolution::pairs() const {
  static const FeatureWeights none;
  return std::visit(Overloaded{[](const UnsolvedFrame&) -> const FeatureWeights& { return none; },
                               [](const auto& s) -> const FeatureWeights& { return s.pairs; }},
                    static_cast<const variant&>(*this));
}

const EnergyTerms& FrameSolution::energy() const {
  static const EnergyTerms none;
  return std::visit(Overloaded{[](const UnsolvedFrame&) -> const EnergyTerms& { return none; },
                               [](const auto& s) -> const EnergyTerms& { return s.energy; }},
                    static_cast<const variant&>(*this));
}

int FrameSolution::iterations() const {
  return std::visit(
      Overloaded{[](const UnsolvedFrame&) { return 0; }, [](const IndependentFrame&) { return 0; },
                 [](const BpFrame& s) { return s.bp.sweeps; }, [](const GlobalFrame& s) { return s.qp.iterations; },
                 [](const PoseSetFrame& s) { return s.bp.sweeps; }},
      static_cast<const variant&>(*this));
}

bool FrameSolution::converged() const {
  return std::visit(
      Overloaded{[](const UnsolvedFrame&) { return false; }, [](const IndependentFrame&) { return true; },
                 [](const BpFrame& s) { return s.bp.converged; }, [](const GlobalFrame& s) { return s.qp.converged; },
                 [](const PoseSetFrame& s) { return s.bp.converged; }},
      static_cast<const variant&>(*this));
}

}  // namespace blendmap::core
