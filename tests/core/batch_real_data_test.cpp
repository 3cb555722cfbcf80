// blendmap batch on the real data (issue 15's "done when"): AnimFace's two optical takes through the committed
// marker map and two synthetic ICT-FaceKit takes (with truth) in one batch on ICT-FaceKit give, take by take, the
// bytes of separate `blendmap retarget` runs; a rerun skips them all; a truncated copy of a take fails alone.
// Skips with a message when ../shared/data is absent.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/util/content_hash.h"
#include "core/util/json.h"
#include "support/test_support.h"

namespace blendmap {
namespace {

namespace fs = std::filesystem;

TEST(BatchRealData, AnimFaceAndSyntheticIctTakesMatchSeparateRetargetRuns) {
  const std::string data = test::sharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent (set BLENDMAP_SHARED_DATA): no real-data batch test";
  test::TempDir dir("blendmap-batch-real");
  const std::string rig = data + "/ict-facekit", map = test::sourceDir() + "/assets/maps/animface_ict.csv";
  // The first 2 s of the Live Link recording drive the synthetic takes (fewer frames, a faster test).
  const std::string liveLink = test::slurp(data + "/livelink/take_60fps.csv");
  size_t cut = 0;
  for (int line = 0; line < 121 && cut != std::string::npos; ++line) cut = liveLink.find('\n', cut + 1);
  ASSERT_NE(cut, std::string::npos);
  const std::string curves = dir.write("livelink_2s.csv", liveLink.substr(0, cut + 1));
  for (const auto& [name, flags] : {std::pair<std::string, std::string>{"syn1", "--markers 60 --seed 2 --lead-in 10"},
                                    {"syn2", "--markers 40 --seed 3 --head-motion --unit-scale 10 --lead-in 10"}}) {
    auto r = test::runCli("synth --rig '" + rig + "' --curves '" + curves + "' --out '" + dir.str(name) +
                          "' --candidates 0-9408 --noise 0.03 --quiet " + flags);
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  const std::string jaw = data + "/animface/JawMoCap.ma", brows = data + "/animface/EyebrowsMoCap.ma";
  const std::string jawText = test::slurp(jaw);
  ASSERT_FALSE(jawText.empty());
  test::spit(dir.str("JawTruncated.ma"), jawText.substr(0, jawText.size() / 3));  // cut inside a key list
  const std::string syn1 = dir.str("syn1"), syn2 = dir.str("syn2");
  dir.write("takes.csv", "take,name,map,truth,holdout\n" + jaw + ",jaw," + map + ",,5\n" + brows + ",eyebrows," + map +
                             ",,5\n" + syn1 + "/markers.csv,ict_syn1," + syn1 + "/map.csv," + syn1 + "/truth.pc2,\n" +
                             syn2 + "/markers.csv,ict_syn2," + syn2 + "/map.csv," + syn2 + "/truth.pc2,4\n" +
                             dir.str("JawTruncated.ma") + ",jaw_truncated," + map + ",,5\n");
  const std::string out = dir.str("out");
  const std::string batch = "batch --manifest '" + dir.str("takes.csv") + "' --rig '" + rig + "' --out '" + out + "'";
  auto r = test::runCli(batch);
  EXPECT_EQ(r.exitCode, 1) << "the truncated take fails\n" << r.output;
  EXPECT_NE(r.output.find("jaw_truncated: failed: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("JawTruncated.ma"), std::string::npos) << "the error names the file\n" << r.output;
  EXPECT_FALSE(fs::exists(out + "/jaw_truncated"));

  // The oracle: separate retarget runs (not for Jaw, whose mesh.pc2 alone is 510 MB per copy: the Eyebrows take
  // covers the AnimFace path with 290 MB).
  const std::vector<std::pair<std::string, std::string>> separate = {
      {"eyebrows", "--take '" + brows + "' --map '" + map + "' --holdout 5"},
      {"ict_syn1", "--take '" + syn1 + "/markers.csv' --map '" + syn1 + "/map.csv' --truth '" + syn1 + "/truth.pc2'"},
      {"ict_syn2",
       "--take '" + syn2 + "/markers.csv' --map '" + syn2 + "/map.csv' --truth '" + syn2 + "/truth.pc2' --holdout 4"}};
  for (const auto& [name, args] : separate) {
    SCOPED_TRACE(name);
    const std::string own = dir.str("single_" + name);
    auto s = test::runCli("retarget --rig '" + rig + "' " + args + " --out '" + own + "' --quiet");
    ASSERT_EQ(s.exitCode, 0) << s.output;
    for (const char* f : {"labels.csv", "curves.csv", "mesh.pc2"}) {
      const fs::path a = out + "/" + name + "/" + f, b = own + "/" + f;
      core::ContentHash ha, hb;
      ha.addFile(a.string());
      hb.addFile(b.string());
      EXPECT_GT(fs::file_size(a), 0u) << f;
      EXPECT_EQ(fs::file_size(a), fs::file_size(b)) << f;
      EXPECT_EQ(ha.value(), hb.value()) << f << " differs from the separate retarget run";
    }
    const core::Json ra = core::Json::parseFile(out + "/" + name + "/report.json");
    const core::Json rb = core::Json::parseFile(own + "/report.json");
    EXPECT_EQ(ra.find("metrics")->dump(), rb.find("metrics")->dump());
    EXPECT_EQ(ra.find("frames")->asNumber(), rb.find("frames")->asNumber());
    fs::remove_all(own);  // hundreds of MB of mesh.pc2
  }
  EXPECT_EQ(core::Json::parseFile(out + "/jaw/report.json").find("frames")->asNumber(), 1590);
  EXPECT_TRUE(core::Json::parseFile(out + "/ict_syn1/report.json").find("metrics")->contains("dense_rms"));

  r = test::runCli(batch);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  for (const char* name : {"jaw", "eyebrows", "ict_syn1", "ict_syn2"})
    EXPECT_NE(r.output.find(std::string(name) + ": skipped"), std::string::npos) << name << "\n" << r.output;
  const std::string summary = test::slurp(out + "/summary.csv");
  EXPECT_NE(summary.find("jaw,skipped,1590,bp,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("jaw_truncated,failed,"), std::string::npos) << summary;
}

}  // namespace
}  // namespace blendmap
