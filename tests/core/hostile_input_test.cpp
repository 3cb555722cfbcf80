// Hostile input (issue 10): numbers that are finite but absurd, counts that overflow, timecode jumps, frame spans
// far beyond any take, non-finite vertices, symlink loops and FIFOs. Each of these once crashed the default command,
// hung, allocated without bound or blamed the wrong file. Each must now be refused where it is read, with a message
// naming the file and line (or frame and marker for binary formats) and the accepted range or the option that raises
// the limit.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fcntl.h>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/align/map_fit.h"
#include "core/formats/livelink.h"
#include "core/formats/marker_map.h"
#include "core/formats/obj_mesh.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/formats/take_c3d.h"
#include "core/formats/take_io.h"
#include "core/formats/take_maya.h"
#include "core/model/feature_graph.h"
#include "core/model/label_set.h"
#include "core/solve/bp_solver.h"
#include "core/util/error.h"
#include "support/grid_rig.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

constexpr const char* kRange = "[-1e7, 1e7]";

// The message of whatever `f` throws: "" for nothing, the text of a core::Error, or "NOT A core::Error: ..." for
// any other exception (filesystem_error, bad_alloc, length_error), so a test fails cleanly instead of aborting.
template <class F>
std::string anyErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("NOT A core::Error: ") + e.what();
  }
  return "";
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

bool contains(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

// ---------------------------------------------------------------------------------------------------------------
// 1. Coordinates beyond the bound, in every take format.

TEST(HostileInput, CsvCoordinateBeyondTheBoundIsRefusedNamingTheLine) {
  TempDir dir("hostile");
  const std::string rows = "frame,marker,x,y,z\n0,a,1,2,3\n0,b,4,5,6\n1,a,1,2,3\n";
  const std::string bad = dir.write("bad.csv", rows + "1,b,4,1e20,6\n");
  const std::string msg = anyErrorOf([&] { loadTake(bad); });
  EXPECT_TRUE(startsWith(msg, bad + ":5:")) << msg;
  EXPECT_TRUE(contains(msg, "marker 'b'")) << msg;
  EXPECT_TRUE(contains(msg, kRange)) << msg;
  // The bound itself is accepted; the next double above it is not.
  EXPECT_EQ(anyErrorOf([&] { loadTake(dir.write("edge.csv", rows + "1,b,-1e7,1e7,6\n")); }), "");
  EXPECT_TRUE(startsWith(anyErrorOf([&] { loadTake(dir.write("over.csv", rows + "1,b,4,5,-1.0000001e7\n")); }),
                         dir.str("over.csv") + ":5:"));
}

TEST(HostileInput, TrcCoordinateBeyondTheBoundIsRefusedNamingTheLine) {
  TempDir dir("hostile");
  const std::string head =
      "PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n60\t60\t2\t2\tmm\n"
      "Frame#\tTime\ta\t\t\tb\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n1\t0\t1\t2\t3\t4\t5\t6\n";
  const std::string bad = dir.write("bad.trc", head + "2\t0.016\t1\t2\t3\t4\t-3e25\t6\n");
  const std::string msg = anyErrorOf([&] { loadTake(bad); });
  EXPECT_TRUE(startsWith(msg, bad + ":8:")) << msg;
  EXPECT_TRUE(contains(msg, "marker 'b'")) << msg;
  EXPECT_TRUE(contains(msg, kRange)) << msg;
  EXPECT_EQ(anyErrorOf([&] { loadTake(dir.write("ok.trc", head + "2\t0.016\t1\t2\t3\t4\t-9e6\t6\n")); }), "");
}

TEST(HostileInput, MayaKeyValueBeyondTheBoundIsRefusedNamingTheLine) {
  TempDir dir("hostile");
  const std::string scene =
      "//Maya ASCII 2017 scene\n"
      "currentUnit -l centimeter -a degree -t film;\n"
      "createNode transform -n \"m\";\n"
      "createNode animCurveTL -n \"m_translateX\";\n"
      "\tsetAttr -s 3 \".ktv[0:2]\" 0 1 1 2\n"  // line 5: the statement starts here
      "\t\t2 1e20;\n";
  const std::string bad = dir.write("bad.ma", scene);
  const std::string msg = anyErrorOf([&] { loadTake(bad); });
  EXPECT_TRUE(startsWith(msg, bad + ":6:")) << msg;  // the line of the number itself
  EXPECT_TRUE(contains(msg, kRange)) << msg;
  // A static translate is a coordinate too.
  const std::string staticBad = dir.write("static.ma",
                                          "//Maya ASCII 2017 scene\ncreateNode transform -n \"m\";\n"
                                          "\tsetAttr \".ty\" 5e9;\n"
                                          "createNode animCurveTL -n \"m_translateX\";\n"
                                          "\tsetAttr \".ktv[0:1]\" 0 1 1 2;\n");
  const std::string msg2 = anyErrorOf([&] { loadTake(staticBad); });
  EXPECT_TRUE(startsWith(msg2, staticBad + ":3:")) << msg2;
  EXPECT_TRUE(contains(msg2, kRange)) << msg2;
}

/// A minimal Intel float-storage C3D: one point (no label), one frame, with the given raw float bits for
/// POINT:USED, POINT:FRAMES, POINT:DATA_START (stored as floats, which the reader accepts) and the point's X.
std::string c3dFixture(uint32_t usedBits, uint32_t framesBits, uint32_t dataStartBits, uint32_t xBits) {
  std::string b;
  auto u8 = [&](std::initializer_list<int> v) {
    for (int x : v) b += static_cast<char>(x);
  };
  auto f32 = [&](uint32_t bits) {
    for (int k = 0; k < 4; ++k) b += static_cast<char>((bits >> (8 * k)) & 0xFF);
  };
  auto text = [&](const std::string& t) { b += t; };
  u8({0x02, 0x50, 0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x01, 0x00, 0x00, 0x00});  // 1 point, frames 1..1
  f32(0xBF800000u);                                                              // scale -1: float storage
  u8({0x03, 0x00, 0x00, 0x00});                                                  // data block 3, no analog
  f32(0x42700000u);                                                              // 60 Hz
  b.resize(512, '\0');
  u8({0x01, 0x50, 0x01, 0x54});
  u8({0x05, 0xFF});
  text("POINT");
  u8({0x03, 0x00, 0x00});
  for (auto [name, bits] : {std::pair<std::string, uint32_t>{"USED", usedBits},
                            {"FRAMES", framesBits},
                            {"DATA_START", dataStartBits},
                            {"SCALE", 0xBF800000u},
                            {"RATE", 0x42700000u}}) {
    u8({static_cast<int>(name.size()), 0x01});
    text(name);
    u8({name == "RATE" ? 0x00 : 0x09, 0x00, 0x04, 0x00});  // RATE is the last record (offset 0)
    f32(bits);
    u8({0x00});
  }
  b.resize(1024, '\0');
  f32(xBits);
  f32(0x40000000u);  // y = 2
  f32(0x40400000u);  // z = 3
  f32(0x00000000u);  // residual 0: valid
  b.resize(1536, '\0');
  return b;
}

constexpr uint32_t kOne = 0x3F800000u, kThree = 0x40400000u, kTwoTo62 = 0x5E800000u, k1e20 = 0x60AD78ECu;

TEST(HostileInput, C3dCoordinateBeyondTheBoundIsRefusedNamingFrameAndMarker) {
  TempDir dir("hostile");
  ASSERT_EQ(anyErrorOf([&] { readTakeC3d(dir.write("ok.c3d", c3dFixture(kOne, kOne, kThree, kOne))); }), "");
  const std::string bad = dir.write("bad.c3d", c3dFixture(kOne, kOne, kThree, k1e20));
  const std::string msg = anyErrorOf([&] { readTakeC3d(bad); });
  EXPECT_TRUE(startsWith(msg, bad + ":")) << msg;
  EXPECT_TRUE(contains(msg, "frame 1")) << msg;
  EXPECT_TRUE(contains(msg, "marker 'point1'")) << msg;
  EXPECT_TRUE(contains(msg, kRange)) << msg;
}

TEST(HostileInput, RetargetWithBpRefusesAnAbsurdCoordinateInsteadOfCrashing) {
  TempDir dir("hostile");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string good = test::writeTinyTake(dir.str("good.csv"), 12);
  std::ifstream in(good);
  std::ostringstream bad;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (n == 40) line = line.substr(0, line.find(',', line.find(',') + 1) + 1) + "1e20,0,0";  // frame,marker,1e20,..
    bad << line << "\n";
  }
  const std::string take = dir.write("bad.csv", bad.str());
  const auto r = test::runCli("retarget --rig '" + rig + "' --take '" + take + "' --out '" + dir.str("out") + "'");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, take + ":40:")) << r.output;
  EXPECT_TRUE(contains(r.output, kRange)) << r.output;
  EXPECT_FALSE(fs::exists(dir.str("out")));
}

TEST(HostileInput, BpNeverReturnsAnInvalidLabel) {
  // Non-finite costs (which the readers now refuse) make every belief NaN; the label BP then picks indexes
  // nothing. That must stop with a named error (an assert in debug builds), never reach LabelSet::poseA.
  const LabelSet labels(4);
  const FeatureGraph graph = graphFromEdges(3, {{0, 1}, {1, 2}});
  BpSolver bp(labels, graph);
  std::vector<float> unary(static_cast<size_t>(3 * labels.size()), 1.0f);
  for (int l = 0; l < labels.size(); ++l) unary[labels.size() + l] = std::numeric_limits<float>::quiet_NaN();
  std::vector<int> out;
#ifdef NDEBUG
  const std::string msg = anyErrorOf([&] { bp.solveFrame(unary.data(), {}, 0.1, 0.1, out, nullptr, 7); });
  EXPECT_TRUE(contains(msg, "frame index 7")) << msg;
  EXPECT_TRUE(contains(msg, "not finite")) << msg;
#else
  EXPECT_DEATH(bp.solveFrame(unary.data(), {}, 0.1, 0.1, out, nullptr, 7), "label");
#endif
  // Finite costs still solve.
  for (int l = 0; l < labels.size(); ++l) unary[labels.size() + l] = 0.5f + 0.1f * l;
  bp.solveFrame(unary.data(), {}, 0.1, 0.1, out);
  for (int l : out) EXPECT_TRUE(l >= 0 && l < labels.size());
}

// ---------------------------------------------------------------------------------------------------------------
// 2. C3D counts stored as floats far beyond any count.

TEST(HostileInput, C3dCountsOutOfRangeAreRefusedNamingTheParameter) {
  TempDir dir("hostile");
  struct Case {
    uint32_t used, frames, dataStart;
    const char* parameter;
  };
  const uint32_t k1e30 = 0x7149F2CAu, kMinus2 = 0xC0000000u, kHalf = 0x3F000000u;
  for (const Case& c : {Case{kTwoTo62, kOne, kThree, "POINT:USED"}, Case{k1e30, kOne, kThree, "POINT:USED"},
                        Case{kHalf, kOne, kThree, "POINT:USED"}, Case{kOne, k1e30, kThree, "POINT:FRAMES"},
                        Case{kOne, kMinus2, kThree, "POINT:FRAMES"}, Case{kOne, kOne, k1e30, "POINT:DATA_START"}}) {
    const std::string path = dir.write("count.c3d", c3dFixture(c.used, c.frames, c.dataStart, kOne));
    const std::string msg = anyErrorOf([&] { readTakeC3d(path); });
    EXPECT_TRUE(startsWith(msg, path + ": ")) << c.parameter << ": " << msg;
    EXPECT_TRUE(contains(msg, c.parameter)) << msg;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// 3. PC2 headers whose sizes overflow.

std::string pc2Header(int32_t points, int32_t samples) {
  std::string b("POINTCACHE2\0", 12);
  auto i32 = [&](int32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  auto f32 = [&](float v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  i32(1);
  i32(points);
  f32(0.0f);
  f32(1.0f);
  i32(samples);
  return b;
}

TEST(HostileInput, Pc2SizesAreCheckedAgainstTheFileBeforeAllocating) {
  TempDir dir("hostile");
  const int32_t big = std::numeric_limits<int32_t>::max();
  for (auto [points, samples] : {std::pair{big, big}, std::pair{big, 1}, std::pair{1, big}, std::pair{65536, 65536}}) {
    const std::string path = dir.write("huge.pc2", pc2Header(points, samples) + std::string(24, '\0'));
    const std::string msg = anyErrorOf([&] { readPc2(path); });
    EXPECT_TRUE(startsWith(msg, path + ": ")) << msg;
    EXPECT_TRUE(contains(msg, "truncated")) << msg;
  }
  // A billion points over no samples: an empty cache, read without allocating anything (found by fuzz_pc2: the
  // one-frame read buffer asked for 14 GB before).
  const std::string empty = dir.write("empty.pc2", pc2Header(1'200'000'000, 0));
  Pc2Header h;
  EXPECT_TRUE(readPc2(empty, &h).empty());
  EXPECT_EQ(h.points, 1'200'000'000);
  // Non-finite or absurd positions in a truth cache are refused naming the sample and point.
  std::string ok = pc2Header(2, 1);
  for (float v : {1.0f, 2.0f, 3.0f, 4.0f, std::numeric_limits<float>::quiet_NaN(), 6.0f})
    ok.append(reinterpret_cast<const char*>(&v), 4);
  const std::string nan = dir.write("nan.pc2", ok);
  const std::string msg = anyErrorOf([&] { readPc2(nan); });
  EXPECT_TRUE(startsWith(msg, nan + ": ")) << msg;
  EXPECT_TRUE(contains(msg, "sample 0, point 1")) << msg;
}

// ---------------------------------------------------------------------------------------------------------------
// 4. Live Link timecodes.

TEST(HostileInput, LiveLinkTimecodesOutOfRangeAreRefusedNamingTheLine) {
  TempDir dir("hostile");
  const std::string head = "Timecode,BlendShapeCount,JawOpen\n";
  struct Case {
    std::string rows;
    int line;
    const char* needle;
  };
  const std::vector<Case> cases = {
      {"00:00:00:00.000,1,0.5\n9999:00:00:00.000,1,0.5\n", 3, "hour"},
      {"00:00:00:00.000,1,0.5\n99:00:00:00.000,1,0.5\n", 3, "hour"},
      {"-1:00:00:00.000,1,0.5\n00:00:00:01.000,1,0.5\n", 2, "hour"},
      {"00:00:00:00.000,1,0.5\n00:60:00:00.000,1,0.5\n", 3, "minute"},
      {"00:00:00:00.000,1,0.5\n00:00:75:00.000,1,0.5\n", 3, "second"},
      {"00:00:00:00.000,1,0.5\n00:00:00:1e300,1,0.5\n", 3, "frame"},
      // Fields in range, but a 23-hour jump: 5 million frames at 60 fps, beyond --max-frames.
      {"00:00:00:00.000,1,0.5\n23:00:00:00.000,1,0.5\n", 3, "--max-frames"},
  };
  for (const auto& c : cases) {
    const std::string path = dir.write("ll.csv", head + c.rows);
    const std::string msg = anyErrorOf([&] { readLiveLinkCsv(path, 60.0); });
    EXPECT_TRUE(startsWith(msg, path + ":" + std::to_string(c.line) + ":")) << c.rows << msg;
    EXPECT_TRUE(contains(msg, c.needle)) << c.rows << msg;
  }
  const LiveLinkTake ok = readLiveLinkCsv(dir.write("ok.csv", head + "23:59:59:58.000,1,0.5\n23:59:59:59.000,1,1\n"));
  EXPECT_EQ(ok.values.rows(), 2);
}

// ---------------------------------------------------------------------------------------------------------------
// 5. Landmark JSON values.

TEST(HostileInput, LandmarkJsonValuesOutOfRangeNameTheJsonFile) {
  TempDir dir("hostile");
  for (const char* v : {"1e20", "-3", "2.5", "3000000000"}) {
    const std::string json =
        dir.write("vertex_indices.json", std::string("{\"idx_to_landmark_verts\": [4, 8, ") + v + "]}");
    const std::string msg = anyErrorOf([&] { readIctLandmarkVertices(json); });
    EXPECT_TRUE(startsWith(msg, json + ": ")) << v << ": " << msg;
    EXPECT_TRUE(contains(msg, "idx_to_landmark_verts[2]")) << msg;
  }
}

TEST(HostileInput, FitMapBlamesTheLandmarkJsonForItsVertices) {
  TempDir dir("hostile");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 3);
  // The landmark list is fine; the JSON's landmark 2 names a vertex the rig (256 vertices) does not have.
  const std::string json = dir.write("vertex_indices.json", "{\"idx_to_landmark_verts\": [17, 20, 99999, 65]}");
  const std::string landmarks = dir.write("landmarks.csv", "marker,landmark\nv17,0\nv20,1\nv65,2\n");
  const auto r = test::runCli("fit-map --rig '" + rig + "' --take '" + take + "' --landmarks '" + landmarks +
                              "' --landmark-json '" + json + "' --out '" + dir.str("map.csv") + "'");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, json + ": ")) << r.output;
  EXPECT_TRUE(contains(r.output, "99999")) << r.output;
}

// ---------------------------------------------------------------------------------------------------------------
// 6. Frame spans and memory.

TEST(HostileInput, CsvFrameSpanBeyondMaxFramesIsRefusedBeforeAllocating) {
  TempDir dir("hostile");
  std::string rows = "frame,marker,x,y,z\n";
  for (int m = 0; m < 13; ++m) rows += "0,m" + std::to_string(m) + ",1,2,3\n";
  const std::string path = dir.write("span.csv", rows + "9999999,m0,1,2,3\n");
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = anyErrorOf([&] { loadTake(path); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(startsWith(msg, path + ": ")) << msg;
  EXPECT_TRUE(contains(msg, "10000000 frames")) << msg;
  EXPECT_TRUE(contains(msg, "--max-frames")) << msg;
  // Refused before allocating ten million frames (which took a minute); a generous bound, not a benchmark.
  EXPECT_LT(seconds, 5.0);
}

TEST(HostileInput, TakeLimitsComeFromTheOptions) {
  TempDir dir("hostile");
  const std::string path = dir.write("t.csv", "frame,marker,x,y,z\n0,a,1,2,3\n0,b,1,2,3\n99,a,1,2,3\n");
  TakeLoadOptions o;
  o.limits.maxFrames = 99;
  const std::string msg = anyErrorOf([&] { loadTake(path, o); });
  EXPECT_TRUE(contains(msg, "100 frames")) << msg;
  EXPECT_TRUE(contains(msg, "--max-frames")) << msg;
  o.limits.maxFrames = 100;
  EXPECT_EQ(loadTake(path, o).numFrames(), 100);
  // 100 frames x 2 markers need a few kB: a budget of 1 kB refuses them naming --max-memory.
  o.limits.maxBytes = 1000;
  const std::string mem = anyErrorOf([&] { loadTake(path, o); });
  EXPECT_TRUE(startsWith(mem, path + ": ")) << mem;
  EXPECT_TRUE(contains(mem, "--max-memory")) << mem;
}

TEST(HostileInput, RigAndTruthMemoryIsEstimatedBeforeLoading) {
  TempDir dir("hostile");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  RigLoadOptions ro;
  ro.limits.maxBytes = 10000;  // the tiny rig needs ~50 kB
  const std::string msg = anyErrorOf([&] { loadRig(rig, ro); });
  EXPECT_TRUE(startsWith(msg, rig + ": ")) << msg;
  EXPECT_TRUE(contains(msg, "--max-memory")) << msg;
  EXPECT_EQ(loadRig(rig).numVertices(), 256);

  std::string pc2 = pc2Header(100, 10);
  pc2.append(100 * 10 * 12, '\0');
  const std::string truth = dir.write("truth.pc2", pc2);
  ReadLimits limits;
  limits.maxBytes = 1000;
  const std::string tmsg = anyErrorOf([&] { readPc2(truth, nullptr, limits); });
  EXPECT_TRUE(startsWith(tmsg, truth + ": ")) << tmsg;
  EXPECT_TRUE(contains(tmsg, "--max-memory")) << tmsg;
  EXPECT_EQ(readPc2(truth).size(), 10u);
}

TEST(HostileInput, RetargetTakesMaxFramesFromTheCommandLine) {
  TempDir dir("hostile");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 12);
  auto r =
      test::runCli("retarget --rig '" + rig + "' --take '" + take + "' --max-frames 11 --out '" + dir.str("out") + "'");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "--max-frames")) << r.output;
  r = test::runCli("retarget --rig '" + rig + "' --take '" + take + "' --max-frames 12 --quiet --out '" +
                   dir.str("out") + "'");
  EXPECT_EQ(r.exitCode, 0) << r.output;
}

// ---------------------------------------------------------------------------------------------------------------
// 7. Non-finite vertices, symlink loops, FIFOs and devices.

TEST(HostileInput, NonFiniteOrAbsurdObjVerticesAreRefusedNamingTheLine) {
  TempDir dir("hostile");
  for (const char* v : {"v nan nan nan", "v 1 inf 2", "v 1 2 -nan", "v 3e9 0 0"}) {
    const std::string path = dir.write("neutral.obj", std::string("v 0 0 0\n") + v + "\nv 1 1 0\nf 1 2 3\n");
    const std::string msg = anyErrorOf([&] { readObj(path); });
    EXPECT_TRUE(startsWith(msg, path + ":2:")) << v << ": " << msg;
    EXPECT_TRUE(contains(msg, kRange)) << msg;
  }
}

TEST(HostileInput, SelfReferencingSymlinkInARigFolderIsAClearError) {
  TempDir dir("hostile");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  fs::create_symlink("loop.obj", dir.path() / "rig" / "loop.obj");
  const std::string msg = anyErrorOf([&] { loadRig(rig); });
  EXPECT_TRUE(contains(msg, "loop.obj")) << msg;
  EXPECT_TRUE(contains(msg, "symbolic link")) << msg;
  EXPECT_FALSE(contains(msg, "NOT A core::Error")) << msg;
}

// Opens the FIFO's write end (non-blocking) until `deadline`, so a reader that blocked on it wakes up and the test
// fails on its message instead of hanging. A reader that refused the FIFO without opening it never needs this.
class FifoUnblocker {
 public:
  explicit FifoUnblocker(std::string path)
      : path_(std::move(path)), thread_([this] {
          const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
          while (!stop_ && std::chrono::steady_clock::now() < deadline) {
            const int fd = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK);
            if (fd >= 0) ::close(fd);
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
        }) {}
  ~FifoUnblocker() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::string path_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(HostileInput, FifosAndDevicesAreRefusedInsteadOfBlocking) {
  TempDir dir("hostile");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const Rig loaded = loadRig(rig);
  struct Reader {
    const char* name;
    std::function<void(const std::string&)> read;
  };
  const std::vector<Reader> readers = {
      {"take.csv", [](const std::string& p) { loadTake(p); }},
      {"take.c3d", [](const std::string& p) { loadTake(p); }},
      {"rig.json", [](const std::string& p) { loadRig(p); }},
      {"neutral.obj", [](const std::string& p) { readObj(p); }},
      {"map.csv", [&](const std::string& p) { readMarkerMap(p, loaded.numVertices()); }},
      {"truth.pc2", [](const std::string& p) { readPc2(p); }},
      {"livelink.csv", [](const std::string& p) { readLiveLinkCsv(p); }},
      {"landmarks.csv", [&](const std::string& p) { readMapLandmarks(p, {}, loaded.numVertices()); }},
  };
  for (const auto& r : readers) {
    const std::string fifo = dir.str(std::string("fifo-") + r.name);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::string msg;
    {
      FifoUnblocker unblock(fifo);
      msg = anyErrorOf([&] { r.read(fifo); });
    }
    EXPECT_TRUE(startsWith(msg, fifo + ": ")) << r.name << ": " << msg;
    EXPECT_TRUE(contains(msg, "not a regular file")) << r.name << ": " << msg;
    // Character devices never end: refused the same way.
    EXPECT_TRUE(contains(anyErrorOf([&] { r.read("/dev/zero"); }), "not a regular file")) << r.name;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// 8. Errors name the file that is wrong.

Take takeWithMarkers(const std::vector<std::string>& names, const Rig& rig, const std::vector<int>& vertices) {
  Take t;
  t.source = "take.csv";
  t.markerNames = names;
  t.frameNumbers = {0};
  t.positions.push_back(Eigen::MatrixXd(names.size(), 3));
  for (size_t m = 0; m < names.size(); ++m) t.positions[0].row(m) = rig.neutral.row(vertices[m]);
  return t;
}

TEST(HostileInput, ACorruptMapRowIsReportedAgainstTheMap) {
  TempDir dir("hostile");
  const Rig rig = test::makeGridRig();
  const Take take = takeWithMarkers({"nose", "chin", "brow"}, rig, {10, 50, 90});
  // Row 3's marker name lost a byte: the take's "chin" has no row, and the map's "chn" matches no take marker.
  const std::string map = dir.write("map.csv", "marker,vertex\nnose,10\nchn,50\nbrow,90\n");
  const MarkerMap m = readMarkerMap(map, rig.numVertices());
  const std::string msg = anyErrorOf([&] { resolveMarkerVertices(take, &m, rig.numVertices()); });
  EXPECT_TRUE(startsWith(msg, map + ":3:")) << msg;
  EXPECT_TRUE(contains(msg, "'chn'")) << msg;
  EXPECT_TRUE(contains(msg, "'chin'")) << msg;
  // A map that lacks a marker without any stray row of its own still names both files.
  const std::string shortMap = dir.write("short.csv", "marker,vertex\nnose,10\nbrow,90\n");
  const MarkerMap s = readMarkerMap(shortMap, rig.numVertices());
  const std::string msg2 = anyErrorOf([&] { resolveMarkerVertices(take, &s, rig.numVertices()); });
  EXPECT_TRUE(contains(msg2, shortMap)) << msg2;
  EXPECT_TRUE(contains(msg2, "chin")) << msg2;
}

TEST(HostileInput, FitMapLandmarkErrorsNameTheLandmarkFile) {
  TempDir dir("hostile");
  const Rig rig = test::makeGridRig();
  const Take take = takeWithMarkers({"v10", "v50", "v90", "v215"}, rig, {10, 50, 90, 215});
  struct Case {
    std::string rows;
    int line;
    const char* needle;
  };
  for (const Case& c :
       {Case{"v10,10\nv50,50\nv10,90\n", 4, "listed twice"}, Case{"v10,10\nv50,50\nnope,90\n", 4, "not in the take"},
        Case{"v10,10\nv50,50\n", 0, "at least three"}}) {
    const std::string path = dir.write("landmarks.csv", "marker,vertex\n" + c.rows);
    MapFitOptions o;
    o.landmarks = readMapLandmarks(path, {}, rig.numVertices());
    const std::string msg = anyErrorOf([&] { fitMarkerMap(take, rig, o); });
    EXPECT_TRUE(startsWith(msg, path + (c.line ? ":" + std::to_string(c.line) + ":" : std::string(": "))))
        << c.rows << msg;
    EXPECT_TRUE(contains(msg, c.needle)) << msg;
  }
}

}  // namespace
}  // namespace blendmap::core
