// The Maya .anim writer (core/export/maya_anim.h, issue 12). Oracles: a small file written out by hand from Maya's
// "Anim File Format" reference, Maya's six named rates, and the command line's file parsed back here (a key reader
// of this test's own) against curves.csv.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/export/maya_anim.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {

TEST(MayaAnim, ASmallTakeIsWrittenAsTheReferenceDescribes) {
  Eigen::MatrixXd curves(3, 2);
  curves << 0.0, 1.0,  //
      0.25, 0.5,       //
      0.125, 0.0;
  const std::string want =
      "animVersion 1.1;\n"
      "mayaVersion 2020;\n"
      "timeUnit film;\n"
      "linearUnit cm;\n"
      "angularUnit deg;\n"
      "startTime 1;\n"
      "endTime 3;\n"
      "anim weight.jawOpen jawOpen face_bs 0 1 0;\n"
      "animData {\n"
      "  input time;\n"
      "  output unitless;\n"
      "  weighted 0;\n"
      "  preInfinity constant;\n"
      "  postInfinity constant;\n"
      "  keys {\n"
      "    1 0 linear linear 1 1 0;\n"
      "    2 0.25 linear linear 1 1 0;\n"
      "    3 0.125 linear linear 1 1 0;\n"
      "  }\n"
      "}\n"
      "anim weight.eyeBlink_L eyeBlink_L face_bs 0 1 1;\n"
      "animData {\n"
      "  input time;\n"
      "  output unitless;\n"
      "  weighted 0;\n"
      "  preInfinity constant;\n"
      "  postInfinity constant;\n"
      "  keys {\n"
      "    1 1 linear linear 1 1 0;\n"
      "    2 0.5 linear linear 1 1 0;\n"
      "    3 0 linear linear 1 1 0;\n"
      "  }\n"
      "}\n";
  EXPECT_EQ(mayaAnim(curves, {"jawOpen", "eyeBlink_L"}, 24.0, "face_bs"), want);
}

TEST(MayaAnim, RatesAreMayasNamedOnesAndOthersSayWhatToResampleTo) {
  EXPECT_EQ(mayaTimeUnit(24), "film");
  EXPECT_EQ(mayaTimeUnit(25), "pal");
  EXPECT_EQ(mayaTimeUnit(30), "ntsc");
  EXPECT_EQ(mayaTimeUnit(48), "show");
  EXPECT_EQ(mayaTimeUnit(50), "palf");
  EXPECT_EQ(mayaTimeUnit(60), "ntscf");
  const std::string e = test::errorOf([] { mayaTimeUnit(59.94); });
  EXPECT_NE(e.find("59.94"), std::string::npos) << e;
  EXPECT_NE(e.find("resample the take to 60 fps (ntscf)"), std::string::npos) << e;
  EXPECT_NE(test::errorOf([] { mayaTimeUnit(120); }).find("60 fps"), std::string::npos);
  const Eigen::MatrixXd one = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_NE(test::errorOf([&] { mayaAnim(one, {"jaw open"}, 24); }).find("'jaw open' is not a Maya attribute name"),
            std::string::npos);
  EXPECT_NE(test::errorOf([&] { mayaAnim(one, {"jaw"}, 24, "bs|1"); }).find("not a Maya node name"), std::string::npos);
  EXPECT_NE(test::errorOf([&] { mayaAnim(Eigen::MatrixXd(0, 1), {"jaw"}, 24); }).find("no frames"), std::string::npos);
}

TEST(MayaAnim, TheCommandLinesCurvesAreTheKeys) {
  test::TempDir dir("blendmap-anim");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 12);
  auto r = test::runCli("retarget --rig '" + rig + "' --take '" + take + "' --fps 30 --out '" + dir.str("out") +
                        "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = test::runCli("export --from '" + dir.str("out") + "' --rig '" + rig + "' --format anim --out '" +
                   dir.str("take.anim") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("timeUnit ntsc"), std::string::npos) << r.output;
  // curves.csv, read here.
  std::ifstream cin(dir.str("out/curves.csv"));
  std::string line;
  std::getline(cin, line);
  std::vector<std::string> names;
  {
    std::stringstream h(line);
    std::string cell;
    std::getline(h, cell, ',');
    while (std::getline(h, cell, ',')) names.push_back(cell);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(cin, line)) {
    std::stringstream l(line);
    std::string cell;
    std::getline(l, cell, ',');
    rows.emplace_back();
    while (std::getline(l, cell, ',')) rows.back().push_back(std::stod(cell));
  }
  // The .anim's keys, read here: per `anim weight.<pose>` block, `<frame> <value> ...;` lines.
  std::ifstream ain(dir.str("take.anim"));
  std::map<std::string, std::vector<std::pair<int, double>>> keys;
  std::string current;
  bool inKeys = false;
  while (std::getline(ain, line)) {
    std::stringstream l(line);
    std::string first;
    l >> first;
    if (first == "anim") {
      std::string attr;
      l >> attr;
      current = attr.substr(attr.find('.') + 1);
    } else if (first == "keys") {
      inKeys = true;
    } else if (first == "}") {
      inKeys = false;
    } else if (inKeys) {
      double value = 0;
      l >> value;
      keys[current].push_back({std::stoi(first), value});
    }
  }
  ASSERT_EQ(keys.size(), names.size());
  for (size_t p = 0; p < names.size(); ++p) {
    const auto& k = keys[names[p]];
    ASSERT_EQ(k.size(), rows.size()) << names[p];
    for (size_t f = 0; f < rows.size(); ++f) {
      EXPECT_EQ(k[f].first, static_cast<int>(f) + 1);
      EXPECT_NEAR(k[f].second, rows[f][p], 1e-8) << names[p] << " frame " << f;
    }
  }
  // A rate Maya has no name for: an error and no file.
  r = test::runCli("retarget --rig '" + rig + "' --take '" + take + "' --fps 59.94 --out '" + dir.str("out2") +
                   "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = test::runCli("export --from '" + dir.str("out2") + "' --rig '" + rig + "' --format anim --out '" +
                   dir.str("bad.anim") + "'");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("resample the take to 60 fps"), std::string::npos) << r.output;
  EXPECT_FALSE(std::ifstream(dir.str("bad.anim")).good());
}

}  // namespace
}  // namespace blendmap::core
