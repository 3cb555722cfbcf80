// The Retargeter's shape: it shares its rig and take instead of copying them, builds each solver kind's own state
// only when that kind is first used, and answers every solve with the FrameSolution alternative of its kind.

#include <gtest/gtest.h>

#include <variant>

#include "core/retarget/retargeter.h"
#include "core/util/error.h"
#include "support/grid_rig.h"

namespace blendmap::core {
namespace {

struct Shared {
  std::shared_ptr<const Rig> rig;
  std::shared_ptr<const Take> take;
  std::vector<int> markers;
};

Shared makeShared() {
  test::GridRigOptions o;
  o.poses = 6;
  Shared s;
  s.markers = test::gridLattice(o, 4);
  s.rig = std::make_shared<const Rig>(test::makeGridRig(o));
  s.take = std::make_shared<const Take>(test::makeGridTake(*s.rig, s.markers, 6, 7));
  return s;
}

RetargetSetup plainSetup() {
  RetargetSetup setup;
  setup.alignment.stabilize = false;
  setup.threads = 1;
  return setup;
}

TEST(Retargeter, SharesTheRigAndTake) {
  const Shared s = makeShared();
  Retargeter a(s.rig, s.take, s.markers, plainSetup());
  Retargeter b(a.sharedRig(), a.sharedTake(), s.markers, plainSetup());
  EXPECT_EQ(&a.rig(), s.rig.get());
  EXPECT_EQ(&b.rig(), &a.rig()) << "a second Retargeter of the take holds the same rig";
  EXPECT_EQ(&b.take(), &a.take());
  EXPECT_EQ(s.rig.use_count(), 3);
  EXPECT_THROW(Retargeter(nullptr, s.take, s.markers, plainSetup()), Error);
}

TEST(Retargeter, BuildsEachSolverKindsStateOnFirstUse) {
  const Shared s = makeShared();
  Retargeter r(s.rig, s.take, s.markers, plainSetup());
  EXPECT_FALSE(r.solverStateBuilt(SolverKind::Global));
  EXPECT_FALSE(r.solverStateBuilt(SolverKind::PoseSets));
  SolveParams p;
  p.solver = SolverKind::Bp;
  r.solve(p);
  p.solver = SolverKind::Independent;
  r.solve(p);
  EXPECT_FALSE(r.solverStateBuilt(SolverKind::Global)) << "pair solvers need no global solver";
  EXPECT_FALSE(r.solverStateBuilt(SolverKind::PoseSets));
  p.solver = SolverKind::Global;
  r.solve(p);
  EXPECT_TRUE(r.solverStateBuilt(SolverKind::Global));
  EXPECT_FALSE(r.solverStateBuilt(SolverKind::PoseSets));
  p.solver = SolverKind::PoseSets;
  p.sets.candidatePoses = 5;
  r.solve(p);
  EXPECT_TRUE(r.solverStateBuilt(SolverKind::PoseSets));
}

TEST(Retargeter, EachKindAnswersWithItsOwnAlternative) {
  const Shared s = makeShared();
  Retargeter r(s.rig, s.take, s.markers, plainSetup());
  const int nf = r.numFeatures();
  for (SolverKind kind : {SolverKind::Independent, SolverKind::Bp, SolverKind::Global, SolverKind::PoseSets}) {
    SolveParams p;
    p.solver = kind;
    p.sets.candidatePoses = 5;
    const TakeSolution sol = r.solve(p);
    ASSERT_EQ(sol.numSolved(), r.numFrames());
    for (const FrameSolution& f : sol.frames) {
      ASSERT_TRUE(f.solved());
      EXPECT_EQ(f.kind(), kind) << solverName(kind);
      EXPECT_EQ(std::holds_alternative<IndependentFrame>(f), kind == SolverKind::Independent);
      EXPECT_EQ(std::holds_alternative<BpFrame>(f), kind == SolverKind::Bp);
      EXPECT_EQ(std::holds_alternative<GlobalFrame>(f), kind == SolverKind::Global);
      EXPECT_EQ(std::holds_alternative<PoseSetFrame>(f), kind == SolverKind::PoseSets);
      EXPECT_EQ(static_cast<int>(f.pairs().labels.size()), nf) << "every kind has pairs for displays";
      if (const GlobalFrame* g = std::get_if<GlobalFrame>(&f)) {
        EXPECT_EQ(g->weights.size(), r.rig().numPoses());
        EXPECT_EQ(f.iterations(), g->qp.iterations);
        // The global mesh is the rig evaluated at its weights, not a blend of the display pairs.
        EXPECT_TRUE(r.blendFrame(f).isApprox(r.rig().evaluate(g->weights)));
      }
      if (const PoseSetFrame* ps = std::get_if<PoseSetFrame>(&f)) {
        EXPECT_EQ(ps->sets.k, p.sets.setSize);
        EXPECT_EQ(ps->sets.numFeatures(), nf);
      }
      if (const BpFrame* bp = std::get_if<BpFrame>(&f)) {
        EXPECT_EQ(f.iterations(), bp->bp.sweeps);
      }
    }
  }
  EXPECT_FALSE(FrameSolution{}.solved());
  EXPECT_THROW(FrameSolution{}.kind(), Error);
  EXPECT_THROW(r.blendFrame(FrameSolution{}), Error);
}

}  // namespace
}  // namespace blendmap::core
