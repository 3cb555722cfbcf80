// Artist constraints (core/model/label_constraints.h, `retarget --constraints`) on the tiny take: a forced set is
// obeyed in its frames and markers only, a forbidden pose never appears (the unconstrained run uses it, so the check
// can fail), a restriction keeps every label inside its list, for BP and the independent baseline, with the take
// schedule too; report.json lists them; bad files get clear errors and write nothing.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/util/json.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap {
namespace {

namespace fs = std::filesystem;

struct Row {
  int frame;
  std::string marker, a, b;
};
std::vector<Row> readRows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream l(line);
    std::string f, m, v, a, b;
    std::getline(l, f, ','), std::getline(l, m, ','), std::getline(l, v, ','), std::getline(l, a, ','),
        std::getline(l, b, ',');
    rows.push_back({std::stoi(f), m, a, b});
  }
  return rows;
}

class Constraints : public ::testing::Test {
 protected:
  void SetUp() override {
    rig = test::writeTinyRig(dir.str("rig"));
    take = test::writeTinyTake(dir.str("take.csv"), 40);
  }
  test::CommandResult retarget(const std::string& json, const std::string& out, const std::string& extra = "") {
    std::string args =
        "retarget --rig '" + rig + "' --take '" + take + "' --quiet --out '" + dir.str(out) + "' " + extra;
    if (!json.empty()) args += " --constraints '" + dir.write(out + ".json", json) + "'";
    return test::runCli(args);
  }
  test::TempDir dir{"blendmap-constraints"};
  std::string rig, take;
};

TEST_F(Constraints, ForcedForbiddenAndRestrictedAreObeyed) {
  ASSERT_EQ(retarget("", "free").exitCode, 0);
  bool usesSmile = false;
  for (const Row& r : readRows(dir.str("free/labels.csv")))
    usesSmile = usesSmile || r.a == "smile_L" || r.b == "smile_L";
  ASSERT_TRUE(usesSmile) << "the free solve must use the pose the constraint forbids";
  for (const std::string solver : {"bp", "independent"})
    for (const std::string schedule : {"causal", "take"}) {
      if (solver == "independent" && schedule == "take") continue;
      SCOPED_TRACE(solver + " " + schedule);
      const std::string out = "c-" + solver + "-" + schedule;
      const auto r = retarget(R"({"constraints": [
        {"markers": ["v17", "v20"], "frames": [10, 20], "force": ["pucker", "brow_L"]},
        {"markers": ["v17", "v20", "v23", "v65", "v68", "v71", "v113", "v116"], "forbid": ["smile_L"]},
        {"markers": ["v209"], "only": ["jawOpen", "brow_R", "smile_R"]}]})",
                              out, "--solver " + solver + " --schedule " + schedule);
      ASSERT_EQ(r.exitCode, 0) << r.output;
      int forced = 0;
      const std::set<std::string> forbidden = {"v17", "v20", "v23", "v65", "v68", "v71", "v113", "v116"};
      const std::set<std::string> only = {"jawOpen", "brow_R", "smile_R"};
      for (const Row& row : readRows(dir.str(out + "/labels.csv"))) {
        const bool inForce = (row.marker == "v17" || row.marker == "v20") && row.frame >= 10 && row.frame <= 20;
        if (inForce) {
          EXPECT_EQ(std::set<std::string>({row.a, row.b}), std::set<std::string>({"pucker", "brow_L"}))
              << row.marker << " frame " << row.frame;
          ++forced;
        } else if (forbidden.count(row.marker)) {
          EXPECT_TRUE(row.a != "smile_L" && row.b != "smile_L") << row.marker << " frame " << row.frame;
        }
        if (row.marker == "v209") {
          EXPECT_TRUE(only.count(row.a) && only.count(row.b)) << "frame " << row.frame;
        }
      }
      EXPECT_EQ(forced, 22);
      const core::Json report = core::Json::parseFile(dir.str(out + "/report.json"));
      ASSERT_TRUE(report.contains("constraints"));
      EXPECT_EQ(report.find("constraints")->find("items")->size(), 3u);
    }
}

TEST_F(Constraints, BadFilesGetClearErrorsAndWriteNothing) {
  auto fails = [&](const std::string& json, const std::string& needle, const std::string& extra = "") {
    const auto r = retarget(json, "bad", extra);
    EXPECT_NE(r.exitCode, 0) << json;
    EXPECT_NE(r.output.find(needle), std::string::npos) << "expected '" << needle << "' in:\n" << r.output;
    EXPECT_FALSE(fs::exists(dir.str("bad")));
  };
  fails(R"({"constraints": [{"markers": ["nobody"], "forbid": ["pucker"]}]})", "marker 'nobody'");
  fails(R"({"constraints": [{"markers": ["v17"], "forbid": ["frown"]}]})", "'frown' is not a pose");
  fails(R"({"constraints": [{"markers": ["v17"], "force": ["pucker"]}]})", "two different poses");
  fails(R"({"constraints": [{"markers": ["v17"], "only": ["pucker"]}]})", "at least two");
  fails(R"({"constraints": [{"markers": ["v17"], "frames": [500, 600], "forbid": ["pucker"]}]})", "no frame");
  fails(R"({"constraints": [{"markers": ["v17"], "forbid": ["pucker"], "force": ["a", "b"]}]})", "exactly one");
  fails(R"({"constraints": [{"markers": ["v17"], "only": ["pucker", "jawOpen"]},
                            {"markers": ["v17"], "force": ["smile_L", "smile_R"]}]})",
        "no pose set");
  fails(R"({"constraints": [{"markers": ["v17"], "forbid": ["pucker"]}]})", "bp and independent", "--solver global");
  fails(R"({"nothing": 1})", "expected {\"constraints\"");
}

}  // namespace
}  // namespace blendmap
