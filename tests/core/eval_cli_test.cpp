// `blendmap eval` end to end on the tiny rig (fast): every solver family, tables, CSV and PNG figures; and
// `--holdout` for every solver: held-out markers take no part in alignment or solve.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/util/json.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

using blendmap::test::runCli;

namespace {
using blendmap::test::slurp;

TEST(EvalCli, RunsEveryFamilyAndWritesTablesAndFigures) {
  blendmap::test::TempDir dir("blendmap-eval");
  const std::string rig = blendmap::test::writeTinyRig(dir.str("rig"));
  const std::string take = blendmap::test::writeTinyTake(dir.str("take.csv"), 30);
  std::ofstream(dir.str("variants.txt")) << "# family ; name ; sweep ; options\n"
                                            "independent ; independent ; 0 ; --solver independent\n"
                                            "bp ; bp k=0.1 ; 0.1 ; --solver bp --ks 0.1 --kt 0.1\n"
                                            "bp ; bp k=1 ; 1 ; --solver bp --ks 1 --kt 1\n"
                                            "global ; global lt=0 ; 0 ; --solver global\n"
                                            "sets3 ; sets3 refit ; 0.1 ; --solver sets --set-size 3 --set-candidates 4 "
                                            "--consensus --refit --refit-smooth 1\n";
  auto r = runCli("eval --rig '" + rig + "' --take '" + take + "' --take-options '--holdout 4' --variants '" +
                  dir.str("variants.txt") + "' --out '" + dir.str("out") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const std::string md = slurp(dir.str("out/take.md"));
  for (const char* name : {"independent", "bp k=0.1", "bp k=1", "global lt=0", "sets3 refit"})
    EXPECT_NE(md.find(std::string("| ") + name + " |"), std::string::npos) << name << "\n" << md;
  EXPECT_EQ(md.find("failed"), std::string::npos) << md;
  EXPECT_NE(md.find("held-out marker RMS"), std::string::npos);
  // Every row against the most accurate regularised global solve (the only one here), which reads 1.000 itself.
  EXPECT_NE(md.find("x global: each row's held-out marker RMS over that of `global lt=0`"), std::string::npos) << md;
  const size_t row = md.find("| global lt=0 |");
  ASSERT_NE(row, std::string::npos);
  const std::string globalRow = md.substr(row, md.find('\n', row) - row);
  EXPECT_NE(globalRow.find("| 1.000 |"), std::string::npos) << globalRow;
  const std::string csv = slurp(dir.str("out/runs.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6) << csv;
  for (const char* png :
       {"take_error_vs_flips.png", "take_error_vs_poses.png", "take_over_time.png", "take_pose_sets.png"}) {
    const std::string bytes = slurp(dir.str(std::string("out/") + png));
    ASSERT_GT(bytes.size(), 100u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
}

TEST(EvalCli, ATakeNameMustBeAFileName) {
  blendmap::test::TempDir dir("blendmap-eval-name");
  const std::string rig = blendmap::test::writeTinyRig(dir.str("rig"));
  const std::string take = blendmap::test::writeTinyTake(dir.str("take.csv"), 10);
  auto r =
      runCli("eval --rig '" + rig + "' --take '" + take + "' --take-name '../escape' --out '" + dir.str("out") + "'");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("--take-name '../escape'"), std::string::npos) << r.output;
}

TEST(EvalCli, HoldoutExcludesMarkersFromAlignmentAndSolveForEverySolver) {
  blendmap::test::TempDir dir("blendmap-holdout");
  const std::string rig = blendmap::test::writeTinyRig(dir.str("rig"));
  const std::string take = blendmap::test::writeTinyTake(dir.str("take.csv"), 20);
  // A corrupted copy: every 4th marker (the held-out ones) is thrown far away. If held-out markers took part in the
  // alignment or the solve, the features' fit would change; it must not.
  std::ifstream in(take);
  std::ofstream out(dir.str("bad.csv"));
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  std::vector<std::string> order;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string frame, marker, x, y, z;
    std::getline(ls, frame, ','), std::getline(ls, marker, ','), std::getline(ls, x, ','), std::getline(ls, y, ','),
        std::getline(ls, z, ',');
    if (std::find(order.begin(), order.end(), marker) == order.end()) order.push_back(marker);
    const size_t m = std::find(order.begin(), order.end(), marker) - order.begin();
    if (m % 4 == 3)
      out << frame << "," << marker << "," << std::stod(x) + 50 << "," << y << "," << z << "\n";
    else
      out << line << "\n";
  }
  out.close();
  for (const char* solver : {"independent", "bp", "global", "sets"}) {
    double rms[2];
    int k = 0;
    for (const std::string& t : {take, dir.str("bad.csv")}) {
      const std::string o = dir.str(std::string("out-") + solver + std::to_string(k));
      auto r = runCli("retarget --rig '" + rig + "' --take '" + t + "' --solver " + solver +
                      " --holdout 4 --quiet --out '" + o + "'");
      ASSERT_EQ(r.exitCode, 0) << r.output;
      const auto rep = blendmap::core::Json::parseFile(o + "/report.json");
      rms[k] = rep.find("metrics")->find("marker_rms")->asNumber();
      EXPECT_EQ(rep.find("features")->asNumber(), 19) << solver;  // 25 markers, 6 held out
      ASSERT_NE(rep.find("metrics")->find("heldout_marker_rms"), nullptr) << solver;
      ++k;
    }
    EXPECT_NEAR(rms[0], rms[1], 1e-9) << solver << ": held-out markers influenced the features' fit";
  }
}

}  // namespace
