// The Live Link Face CSV writer (core/export/livelink_export.h, issue 12). Oracles: the header of the real Live Link
// Face recording in ../shared/data (the column order Unreal expects), our Live Link reader (formats/livelink.h, which
// shares nothing with the writer) reading the file back, hand-computed channel values for a channel map, and the
// round trip real recording -> ICT-FaceKit pose curves -> Live Link CSV, which must give the recording's curves again.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "core/export/livelink_export.h"
#include "core/formats/livelink.h"
#include "core/formats/rig_io.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {

using test::runCli;

const std::vector<std::string> kPoses = {"eyeBlink_L", "jawOpen", "jawLeft", "browInnerUp_L", "browInnerUp_R", "other"};

int channel(const std::string& arkit) {
  const auto& n = liveLinkBlendShapeNames();
  return static_cast<int>(std::find(n.begin(), n.end(), arkit) - n.begin());
}

TEST(LiveLinkExport, TimecodesCountFramesWithinTheSecond) {
  EXPECT_EQ(liveLinkTimecode(0, 60), "00:00:00:00.000");
  EXPECT_EQ(liveLinkTimecode(59, 60), "00:00:00:59.000");
  EXPECT_EQ(liveLinkTimecode(61, 60), "00:00:01:01.000");
  EXPECT_EQ(liveLinkTimecode(45, 30), "00:00:01:15.000");
  EXPECT_EQ(liveLinkTimecode(60L * 3661, 60), "01:01:01:00.000");
}

TEST(LiveLinkExport, TheDefaultMapInvertsTheImportBinding) {
  const ChannelMap map = defaultChannelMap(kPoses);
  ASSERT_EQ(map.channels.size(), 52u);
  ASSERT_EQ(liveLinkRotationNames().size(), 9u);
  const auto& blink = map.channels[channel("EyeBlinkLeft")];
  ASSERT_EQ(blink.sources.size(), 1u);
  EXPECT_EQ(blink.sources[0].pose, 0);
  EXPECT_EQ(map.channels[channel("JawLeft")].sources[0].pose, 2) << "ICT keeps jawLeft whole";
  const auto& inner = map.channels[channel("BrowInnerUp")];
  ASSERT_EQ(inner.sources.size(), 2u) << "BrowInnerUp <- the mean of browInnerUp_L and _R";
  EXPECT_EQ(inner.sources[0].weight, 0.5);
  const auto unmapped = map.unmapped();
  EXPECT_EQ(unmapped.size(), 52u - 4u);
  EXPECT_NE(std::find(unmapped.begin(), unmapped.end(), "TongueOut"), unmapped.end());
}

TEST(LiveLinkExport, OurReaderReadsTheFileBackWithTheMapsValues) {
  test::TempDir dir("blendmap-livelink");
  Eigen::MatrixXd curves(3, 6);
  curves << 0.1, 0.2, 0.3, 0.4, 0.6, 0.9,  //
      0.5, 1.0, 0.0, 0.2, 0.2, 0.9,        //
      0.9, 0.7, 0.25, 1.0, 0.0, 0.9;
  // A map file: JawOpen from jawOpen and jawLeft with a gain, an offset and a clamp; EyeBlinkLeft off.
  const std::string mapPath = dir.write("map.json", R"({"channels": {
      "JawOpen": {"poses": {"jawOpen": 1.0, "jawLeft": 0.5}, "gain": 0.8, "offset": 0.05, "clamp": [0, 0.9]},
      "EyeBlinkLeft": {}}})");
  const ChannelMap map = readChannelMap(mapPath, kPoses);
  const std::string csv = dir.write("take.csv", liveLinkCsv(curves, 60.0, map));
  const LiveLinkTake back = readLiveLinkCsv(csv, 60.0);
  ASSERT_EQ(back.values.rows(), 3);
  ASSERT_EQ(back.channels.size(), 61u);
  EXPECT_EQ(back.droppedFrames, 0);
  for (int f = 0; f < 3; ++f) {
    const double jaw = std::clamp(0.8 * (curves(f, 1) + 0.5 * curves(f, 2)) + 0.05, 0.0, 0.9);
    EXPECT_NEAR(back.values(f, channel("JawOpen")), jaw, 1e-10) << f;
    EXPECT_NEAR(back.values(f, channel("BrowInnerUp")), 0.5 * (curves(f, 3) + curves(f, 4)), 1e-10) << f;
    EXPECT_EQ(back.values(f, channel("EyeBlinkLeft")), 0.0) << "unmapped by the file";
    EXPECT_EQ(back.values(f, channel("TongueOut")), 0.0);
    for (int r = 52; r < 61; ++r) EXPECT_EQ(back.values(f, r), 0.0) << back.channels[r];
  }
  // "defaults": false keeps only the listed channels.
  const ChannelMap only = readChannelMap(dir.write("only.json", R"({"defaults": false, "channels": {
      "JawOpen": {"poses": {"jawOpen": 1}}}})"),
                                         kPoses);
  EXPECT_EQ(only.unmapped().size(), 51u);
}

TEST(LiveLinkExport, BadChannelMapsNameTheFileAndTheKey) {
  test::TempDir dir("blendmap-livelink-bad");
  auto error = [&](const std::string& text) {
    const std::string path = dir.write("map.json", text);
    return test::errorOf([&] { readChannelMap(path, kPoses); });
  };
  EXPECT_NE(error(R"({"channels": {"JawOpened": {}}})").find("channels.JawOpened: not an ARKit"), std::string::npos);
  EXPECT_NE(error(R"({"channels": {"JawOpen": {"poses": {"mouthOpen": 1}}}})").find("no pose 'mouthOpen'"),
            std::string::npos);
  EXPECT_NE(error(R"({"channels": {"JawOpen": {"clamp": [1, 0]}}})").find("low end exceeds"), std::string::npos);
  EXPECT_NE(error(R"({"channels": {"JawOpen": {"gain": "x"}}})").find("JawOpen.gain must be a finite number"),
            std::string::npos);
  EXPECT_NE(error(R"({"channels": {"JawOpen": {"scale": 2}}})").find("unknown key 'scale'"), std::string::npos);
  EXPECT_NE(error(R"([1, 2])").find("map.json"), std::string::npos);
  EXPECT_NE(error(R"({"channels": {"JawOpen": {)").find("map.json"), std::string::npos) << "truncated JSON";
}

TEST(LiveLinkExport, TheCommandLineWritesTheCsvAndListsWhatIsUnmapped) {
  test::TempDir dir("blendmap-livelink-cli");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 20);
  auto r = runCli("retarget --rig '" + rig + "' --take '" + take + "' --out '" + dir.str("out") + "' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = runCli("export --from '" + dir.str("out") + "' --rig '" + rig + "' --format livelink --out '" +
             dir.str("take_ll.csv") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("1 of 52 ARKit channels mapped"), std::string::npos) << r.output;  // jawOpen only
  EXPECT_NE(r.output.find("TongueOut"), std::string::npos) << r.output;
  const LiveLinkTake back = readLiveLinkCsv(dir.str("take_ll.csv"), 60.0);
  EXPECT_EQ(back.values.rows(), 20);
  // A bad map: an error, and no file.
  dir.write("bad.json", R"({"channels": {"JawOpen": {"poses": {"nope": 1}}}})");
  r = runCli("export --from '" + dir.str("out") + "' --rig '" + rig + "' --format livelink --channel-map '" +
             dir.str("bad.json") + "' --out '" + dir.str("bad_ll.csv") + "'");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.output.find("no pose 'nope'"), std::string::npos) << r.output;
  EXPECT_FALSE(std::ifstream(dir.str("bad_ll.csv")).good());
}

TEST(LiveLinkExport, TheRealRecordingRoundTripsThroughIctFaceKit) {
  const std::string data = test::sharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: skipping the Live Link round trip on real data";
  const std::string recording = data + "/livelink/take_60fps.csv";
  // Epic's column order is the recording's.
  std::ifstream in(recording);
  std::string header;
  std::getline(in, header);
  std::string ours = "Timecode,BlendShapeCount";
  for (const auto& n : liveLinkBlendShapeNames()) ours += "," + n;
  for (const auto& n : liveLinkRotationNames()) ours += "," + n;
  if (!header.empty() && header.back() == '\r') header.pop_back();
  EXPECT_EQ(ours, header);

  const Rig rig = loadRig(data + "/ict-facekit");
  const LiveLinkTake take = readLiveLinkCsv(recording, 60.0);
  const CurveBinding bound = bindLiveLink(take, rig);
  test::TempDir dir("blendmap-livelink-ict");
  const std::string csv = dir.write("ict.csv", liveLinkCsv(bound.weights, 60.0, defaultChannelMap(rig.poseNames)));
  const LiveLinkTake back = readLiveLinkCsv(csv, 60.0);
  ASSERT_EQ(back.values.rows(), take.values.rows());
  int compared = 0;
  double worst = 0.0;
  for (size_t c = 0; c < liveLinkBlendShapeNames().size(); ++c) {
    const std::string& name = liveLinkBlendShapeNames()[c];
    if (std::find(bound.unmatched.begin(), bound.unmatched.end(), name) != bound.unmatched.end()) continue;
    const auto it = std::find(take.channels.begin(), take.channels.end(), name);
    ASSERT_NE(it, take.channels.end()) << name;
    const int src = static_cast<int>(it - take.channels.begin());
    for (Eigen::Index f = 0; f < take.values.rows(); ++f)
      worst = std::max(worst, std::abs(back.values(f, c) - std::clamp(take.values(f, src), 0.0, 1.0)));
    ++compared;
  }
  EXPECT_GE(compared, 50) << "ICT-FaceKit drives all ARKit channels but TongueOut and a few";
  EXPECT_LT(worst, 1e-9) << "import then export gives the recording's curves again";
}

}  // namespace
}  // namespace blendmap::core
