// The enum <-> name tables (core/util/enum_names.h): every value of each core enum has exactly one written name that
// parses back to it, aliases parse but are never written, and an unknown name is refused with the accepted ones.

#include "core/util/enum_names.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "core/align/alignment.h"
#include "core/align/stable_markers.h"
#include "core/blend/pose_set_blender.h"
#include "core/export/rig_unit.h"
#include "core/math/pose_pair_qp.h"
#include "core/model/cost_scale.h"
#include "core/model/feature_graph.h"
#include "core/retarget/frame_solution.h"
#include "core/retarget/global_solver.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

// Every enumerator (listed here by hand, so that a new one without a name fails) round-trips through its name, the
// written names are distinct, and each is the first entry of its value in the table.
template <class E, std::size_t N>
void expectRoundTrip(const EnumNames<E, N>& table, const std::vector<E>& values, const std::vector<std::string>& want) {
  std::vector<std::string> written;
  for (E v : values) {
    const std::string name = table.str(v);
    EXPECT_NE(name, "?");
    const auto back = table.find(name);
    ASSERT_TRUE(back.has_value()) << name;
    EXPECT_EQ(*back, v) << name;
    written.push_back(name);
  }
  EXPECT_EQ(written, want);
  EXPECT_EQ(table.names(), want) << "names() lists exactly the written names, in table order";
  EXPECT_EQ(std::set<std::string>(written.begin(), written.end()).size(), written.size());
}

TEST(EnumNames, CoreTablesRoundTrip) {
  expectRoundTrip(kGraphKindNames, {GraphKind::GeodesicVoronoi, GraphKind::KNearest, GraphKind::MeshEdges},
                  {"geodesic", "knn", "mesh"});
  expectRoundTrip(kWeightDomainNames, {WeightDomain::Simplex, WeightDomain::Box}, {"simplex", "box"});
  expectRoundTrip(kSetBlendModeNames, {SetBlendMode::Partition, SetBlendMode::PerPose}, {"partition", "per-pose"});
  expectRoundTrip(kDisplacementReferenceNames,
                  {DisplacementReference::Auto, DisplacementReference::RigNeutral, DisplacementReference::NeutralFrame},
                  {"auto", "rig", "take"});
  expectRoundTrip(kCostScaleNames, {CostScale::Take, CostScale::Rig, CostScale::Raw}, {"take", "rig", "raw"});
  expectRoundTrip(kStableChoiceNames, {StableChoice::Auto, StableChoice::Rig, StableChoice::Take},
                  {"auto", "rig", "take"});
  expectRoundTrip(kSolverKindNames, {SolverKind::Bp, SolverKind::Independent, SolverKind::Global, SolverKind::PoseSets},
                  {"bp", "independent", "global", "sets"});
  EXPECT_EQ(test::errorOf([] { parseSolverKind("BP"); }), "unknown solver 'BP' (use bp, independent, global or sets)");
  expectRoundTrip(kGlobalRegularisationNames,
                  {GlobalRegularisation::Auto, GlobalRegularisation::Off, GlobalRegularisation::Manual},
                  {"auto", "off", "manual"});
  expectRoundTrip(kRigUnitNames, {RigUnit::Centimetre, RigUnit::Millimetre, RigUnit::Metre}, {"cm", "mm", "m"});
}

TEST(EnumNames, AliasesParseButAreNotWrittenOrListed) {
  EXPECT_EQ(parseGraphKind("voronoi"), GraphKind::GeodesicVoronoi);
  EXPECT_EQ(graphKindName(GraphKind::GeodesicVoronoi), "geodesic");
  EXPECT_EQ(kGraphKindNames.list(), "geodesic, knn or mesh");
  EXPECT_EQ(kGraphKindNames.list("|"), "geodesic|knn|mesh");
}

TEST(EnumNames, UnknownNamesAreRefusedWithTheAcceptedOnes) {
  EXPECT_EQ(test::errorOf([] { parseGraphKind("delaunay"); }),
            "unknown graph kind 'delaunay' (use geodesic, knn or mesh)");
  EXPECT_EQ(test::errorOf([] { kWeightDomainNames.parse("Simplex"); }),
            "unknown weight domain 'Simplex' (use simplex or box)");
  EXPECT_EQ(test::errorOf([] { kSetBlendModeNames.parse(""); }), "unknown blend mode '' (use partition or per-pose)");
  EXPECT_EQ(test::errorOf([] { kDisplacementReferenceNames.parse("neutral"); }),
            "unknown displacement reference 'neutral' (use auto, rig or take)");
  EXPECT_FALSE(kWeightDomainNames.find("simplex ").has_value()) << "names match exactly";
}

TEST(EnumNames, JoinNamesReadsAsAList) {
  EXPECT_EQ(joinNames({}), "");
  EXPECT_EQ(joinNames({"a"}), "a");
  EXPECT_EQ(joinNames({"a", "b"}), "a or b");
  EXPECT_EQ(joinNames({"a", "b", "c"}), "a, b or c");
  EXPECT_EQ(joinNames({"a", "b", "c"}, "|"), "a|b|c");
}

}  // namespace
}  // namespace blendmap::core
