// blendmap-fuzz-inputs <fuzz folder>: writes the seed corpora (corpus/<target>/) and the regression inputs of
// issue 10 (regressions/<target>/) that are committed in fuzz/. Deterministic: a rerun rewrites the same bytes.
//
// Seeds are small, valid files of every reader, written by the library's own writers where it has one (take CSV,
// TRC, C3D in every storage and processor, PC2, maps, sessions, rigs) and by hand after the tests' inline fixtures
// where it has none (Maya ASCII, Live Link, landmarks, presets as in assets/presets). Regression inputs are the
// crashes and absurd values the issue lists, one file each, named after what they hold. Nothing here comes from
// ../shared/data.

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/formats/marker_map.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_cache.h"
#include "core/formats/take_c3d.h"
#include "core/formats/take_io.h"
#include "core/util/error.h"
#include "fuzz/fuzz_checks.h"
#include "support/c3d_writer.h"
#include "support/maya_scenes.h"
#include "support/test_support.h"
#ifdef BLENDMAP_FUZZ_HAS_STUDIO
#include "app/studio/session.h"
#endif

namespace fs = std::filesystem;
using namespace blendmap;

namespace {
using blendmap::test::slurp;

fs::path gRoot;
fs::path gWork;  // where the library's writers write (they name the file inside it, so paths stay relative)

void put(const std::string& kind, const std::string& target, const std::string& name, const std::string& bytes) {
  const fs::path dir = gRoot / kind / target;
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary | std::ios::trunc) << bytes;
}
void seed(const std::string& target, const std::string& name, const std::string& bytes) {
  put("corpus", target, name, bytes);
}
void regression(const std::string& target, const std::string& name, const std::string& bytes) {
  put("regressions", target, name, bytes);
}

// A take of `markers` markers v<index> on the fuzz rig's lattice (rows, columns 1, 3, 5, 7 of an 8 x 8 grid) over
// `frames` frames, with one missing sample; `absurd` replaces marker 1's x on frame 1 (0: none).
core::Take makeTake(int markers, int frames, double absurd = 0.0) {
  core::Take t;
  t.source = "seed";
  t.fps = 60.0;
  for (int m = 0; m < markers; ++m) {
    const int r = 1 + 2 * (m / 4), c = 1 + 2 * (m % 4);
    t.markerNames.push_back("v" + std::to_string(r * 8 + c));
  }
  for (int f = 0; f < frames; ++f) {
    Eigen::MatrixXd P(markers, 3);
    for (int m = 0; m < markers; ++m) {
      const int r = 1 + 2 * (m / 4), c = 1 + 2 * (m % 4);
      const double x = c - 3.5, y = r - 3.5;
      P.row(m) << x + 0.05 * f * std::sin(m), y - 0.1 * f * (m % 3 == 0), 2.0 - 0.05 * (x * x + y * y);
    }
    if (f == 2 && markers > 3) P.row(3).setConstant(std::nan(""));
    if (f == 1 && absurd != 0.0) P(1, 0) = absurd;
    t.frameNumbers.push_back(10 + f);
    t.positions.push_back(P);
  }
  return t;
}

// A coordinate the writers accept, written where a regression needs 1e20 and then replaced in the file's bytes:
// as text (CSV, TRC, Maya ASCII print it as "4321.5") or as a little-endian float (C3D, Intel float storage).
constexpr double kStandIn = 4321.5;
constexpr const char* kAbsurdFixed = "100000000000000000000.000000";  // 1e20 as "%f" prints it

// `absurd` is 1e20 as the format's writer would print it.
std::string withAbsurdText(std::string text, const std::string& absurd) {
  const std::string from = "4321.5";
  const size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
    throw core::Error("make_inputs: the stand-in coordinate is not written exactly once");
  size_t end = at + from.size();
  while (end < text.size() && text[end] == '0') ++end;  // "%f" pads it to 4321.500000
  return text.replace(at, end - at, absurd);
}

std::string withAbsurdFloat(std::string bytes) {
  const float from = static_cast<float>(kStandIn), to = 1e20f;
  char f[4], t[4];
  std::memcpy(f, &from, 4);
  std::memcpy(t, &to, 4);
  const size_t at = bytes.find(std::string(f, 4));
  if (at == std::string::npos || bytes.find(std::string(f, 4), at + 1) != std::string::npos)
    throw core::Error("make_inputs: the stand-in coordinate is not written exactly once");
  return bytes.replace(at, 4, std::string(t, 4));
}

std::string takeCsv(const core::Take& t) {
  return core::takeCsvText(t);
}

std::string takeTrc(const core::Take& t) {
  core::writeTakeTrc(t, "take.trc");
  return slurp(gWork / "take.trc");
}

std::string takeC3d(const core::Take& t, const test::C3dWriteOptions& o = {}) {
  test::writeTakeC3d(t, "take.c3d", o);
  return slurp(gWork / "take.c3d");
}

// A baked Maya ASCII scene of a take, as AnimFace's files are laid out: transforms under a group, one animCurveTL
// per axis connected to it, keys every 0.4 film frames (60 Hz), key lists wrapped over lines.
std::string takeMaya(const core::Take& t, bool connect = true, const char* unit = "centimeter",
                     const char* time = "film") {
  std::ostringstream o;
  o.precision(17);
  o << "//Maya ASCII 2017 scene\n//Name: seed.ma\nrequires maya \"2017\";\n";
  o << "currentUnit -l " << unit << " -a degree -t " << time << ";\n";
  o << "createNode transform -s -n \"persp\";\n\tsetAttr \".t\" -type \"double3\" 9 76 40 ;\n";
  o << "createNode camera -s -n \"perspShape\" -p \"persp\";\n";
  o << "createNode transform -n \"MoCap\";\n";
  for (const auto& m : t.markerNames) o << "createNode transform -n \"" << m << "\" -p \"MoCap\";\n";
  const char* axis = "XYZ";
  for (int m = 0; m < t.numMarkers(); ++m)
    for (int k = 0; k < 3; ++k) {
      const std::string curve = t.markerNames[m] + "_translate" + axis[k];
      o << "createNode animCurveTL -n \"" << curve << "\";\n\tsetAttr \".tan\" 18;\n";
      std::vector<std::pair<double, double>> keys;
      for (int f = 0; f < t.numFrames(); ++f)
        if (t.present(f, m)) keys.emplace_back(0.4 * t.frameNumbers[f], t.positions[f](m, k));
      o << "\tsetAttr -s " << keys.size() << " \".ktv\";\n";
      o << "\tsetAttr \".ktv[0:" << keys.size() - 1 << "]\" ";
      for (size_t i = 0; i < keys.size(); ++i) o << (i % 2 ? " " : "\n\t\t ") << keys[i].first << " " << keys[i].second;
      o << ";\n";
    }
  if (connect) {
    const char* attr[3] = {"tx", "ty", "tz"};
    for (const auto& m : t.markerNames)
      for (int k = 0; k < 3; ++k)
        o << "connectAttr \"" << m << "_translate" << axis[k] << ".o\" \"" << m << "." << attr[k] << "\";\n";
  }
  o << "// End of seed.ma\n";
  return o.str();
}

// An n x n grid OBJ; `pose` bumps the middle vertices.
std::string gridObj(int n, double pose, bool triangles = false) {
  std::ostringstream o;
  o << "# seed grid\n";
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double bump = (r > 0 && c > 0 && r + 1 < n && c + 1 < n) ? pose * (1 + r * c % 3) : 0.0;
      o << "v " << c << " " << r << " " << 0.1 * (r + c) + bump << "\n";
    }
  for (int r = 0; r + 1 < n; ++r)
    for (int c = 0; c + 1 < n; ++c) {
      const int a = r * n + c + 1;
      if (triangles)
        o << "f " << a << " " << a + 1 << " " << a + n + 1 << "\nf " << a << " " << a + n + 1 << " " << a + n << "\n";
      else
        o << "f " << a << " " << a + 1 << " " << a + n + 1 << " " << a + n << "\n";
    }
  return o.str();
}

// Byte helpers for hand-built binary files (little-endian).
struct Bytes {
  std::string s;
  Bytes& u8(std::initializer_list<int> v) {
    for (int x : v) s += static_cast<char>(x);
    return *this;
  }
  Bytes& text(const std::string& t) {
    s += t;
    return *this;
  }
  Bytes& i32(int32_t v) {
    for (int k = 0; k < 4; ++k) s += static_cast<char>((static_cast<uint32_t>(v) >> (8 * k)) & 0xFF);
    return *this;
  }
  Bytes& f32(float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    return i32(static_cast<int32_t>(u));
  }
  Bytes& padTo(size_t n) {
    s.resize(n, '\0');
    return *this;
  }
};

// Intel float-storage C3D with one point, POINT:USED stored as a float (type 4) of value `used`, one frame.
std::string c3dWithFloatUsed(float used) {
  Bytes b;
  b.u8({0x02, 0x50}).u8({0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x01, 0x00, 0x00, 0x00});  // 1 point, frames 1..1
  b.f32(-1.0f).u8({0x03, 0x00, 0x00, 0x00}).f32(60.0f);  // scale -1 (float data), data block 3, 60 Hz
  b.padTo(512);
  b.u8({0x01, 0x50, 0x01, 0x54});
  b.u8({0x05, 0xFF}).text("POINT").u8({0x03, 0x00, 0x00});
  b.u8({0x04, 0x01}).text("USED").u8({0x09, 0x00, 0x04, 0x00}).f32(used).u8({0x00});
  b.u8({0x05, 0x01}).text("SCALE").u8({0x09, 0x00, 0x04, 0x00}).f32(-1.0f).u8({0x00});
  b.u8({0x04, 0x01}).text("RATE").u8({0x09, 0x00, 0x04, 0x00}).f32(60.0f).u8({0x00});
  b.u8({0x0A, 0x01}).text("DATA_START").u8({0x07, 0x00, 0x02, 0x00, 0x03, 0x00, 0x00});
  b.u8({0x06, 0x01}).text("FRAMES").u8({0x00, 0x00, 0x02, 0x00, 0x01, 0x00, 0x00});  // last record
  b.padTo(1024);
  b.f32(1.0f).f32(2.0f).f32(3.0f).f32(0.0f);
  return b.padTo(1536).s;
}

std::string pc2(int32_t points, int32_t samples, bool withData) {
  Bytes b;
  b.text(std::string("POINTCACHE2\0", 12)).i32(1).i32(points).f32(0.0f).f32(1.0f).i32(samples);
  if (withData)
    for (int s = 0; s < samples; ++s)
      for (int p = 0; p < points; ++p) b.f32(0.5f * p).f32(static_cast<float>(s)).f32(-1.0f * p);
  return b.s;
}

const char* kLiveLinkHeader =
    "Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,EyeLookUpLeft,"
    "EyeSquintLeft,EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,EyeLookOutRight,EyeLookUpRight,"
    "EyeSquintRight,EyeWideRight,JawForward,JawRight,JawLeft,JawOpen,MouthClose,MouthFunnel,MouthPucker,MouthRight,"
    "MouthLeft,MouthSmileLeft,MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,MouthDimpleRight,"
    "MouthStretchLeft,MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,MouthShrugUpper,"
    "MouthPressLeft,MouthPressRight,MouthLowerDownLeft,MouthLowerDownRight,MouthUpperUpLeft,MouthUpperUpRight,"
    "BrowDownLeft,BrowDownRight,BrowInnerUp,BrowOuterUpLeft,BrowOuterUpRight,CheekPuff,CheekSquintLeft,"
    "CheekSquintRight,NoseSneerLeft,NoseSneerRight,TongueOut,HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,"
    "LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll\n";

// A full-width Live Link row (52 blend shapes and 9 angles).
std::string liveLinkRow(const std::string& timecode, double v) {
  std::ostringstream o;
  o << timecode << ",61";
  for (int c = 0; c < 61; ++c) o << "," << (c % 7 == 0 ? v : 0.01 * c);
  o << "\n";
  return o.str();
}

std::string liveLinkSmall(const std::vector<std::string>& timecodes) {
  std::string s = "Timecode,BlendShapeCount,EyeBlinkLeft,EyeBlinkRight,JawOpen,MouthSmileLeft,BrowInnerUp,HeadYaw\n";
  for (size_t k = 0; k < timecodes.size(); ++k)
    s += timecodes[k] + ",5," + std::to_string(0.1 * k) + ",0.2,0.5," + std::to_string(1.0 - 0.1 * k) + ",0.3,-0.1\n";
  return s;
}

void seeds() {
  // A rig cache entry as the cache writes it, and the same truncated inside its payload.
  {
    const fs::path cache = gWork / "rig_cache";
    core::RigCacheStatus status;
    core::loadRigCached(fuzz::rigCacheFuzzRig(), {}, core::RigCacheOptions{cache.string(), ""}, &status);
    const std::string entry = slurp(status.file);
    if (entry.empty()) throw core::Error("the rig cache wrote no entry");
    seed("rig_cache", "entry.bin", entry);
    seed("rig_cache", "truncated.bin", entry.substr(0, entry.size() - 20));
  }
  // Rigs.
  seed("obj", "grid_quads.obj", gridObj(4, 0.0));
  seed("obj", "grid_triangles.obj", gridObj(3, 0.0, true));
  seed("obj", "ngon_negative_indices.obj",
       "o face\nv 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 1.5 0\nv -0.5 1 0\nvt 0 0\nvn 0 0 1\n"
       "f -5/1/1 -4/1/1 -3/1/1 -2/1/1 -1/1/1\n");
  seed("rig_folder", "neutral_two_poses.txt",
       fuzz::packRigFolder({{"Neutral.obj", gridObj(4, 0.0), ""},
                            {"smile_L.obj", gridObj(4, 0.3), ""},
                            {"jawOpen.obj", gridObj(4, -0.2), ""}}));
  seed("rig_folder", "triangles.txt",
       fuzz::packRigFolder({{"face_neutral.obj", gridObj(3, 0.0, true), ""}, {"a.obj", gridObj(3, 0.4, true), ""}}));
  seed("rig_json", "pose_list.json", "{\"neutral\": \"neutral.obj\", \"poses\": [\"a.obj\", \"b.obj\"]}\n");
  seed("rig_json", "pose_names.json",
       "{\n  \"neutral\": \"neutral.obj\",\n  \"poses\": {\"smile_L\": \"a.obj\", \"frown\": \"b.obj\"}\n}\n");

  // Takes: 16 markers on the fuzz rig's lattice, 4 frames, one missing sample.
  const core::Take take = makeTake(16, 4);
  seed("take_csv", "lattice.csv", takeCsv(take));
  seed("take_csv", "fps_comment.csv", "# blendmap take\n# fps: 30\n" + takeCsv(makeTake(4, 3)));
  seed("take_trc", "lattice.trc", takeTrc(take));
  seed("take_trc", "small.trc", takeTrc(makeTake(4, 3)));
  seed("take_maya", "lattice.ma", takeMaya(makeTake(8, 4)));
  seed("take_maya", "names_mm_ntsc.ma", takeMaya(makeTake(3, 3), false, "millimeter", "ntsc"));
  seed("take_maya", "two_markers.ma", test::twoMarkerMayaScene());
  {
    test::C3dWriteOptions o;
    seed("take_c3d", "intel_float.c3d", takeC3d(take, o));
    o.storage = core::C3dStorage::Integer;
    o.analogChannels = 2;
    o.analogSamplesPerFrame = 2;
    seed("take_c3d", "intel_integer_analog.c3d", takeC3d(makeTake(4, 3), o));
    o = {};
    o.processor = core::C3dProcessor::Dec;
    seed("take_c3d", "dec_float.c3d", takeC3d(makeTake(4, 3), o));
    o.processor = core::C3dProcessor::Mips;
    o.storage = core::C3dStorage::Integer;
    seed("take_c3d", "mips_integer.c3d", takeC3d(makeTake(4, 3), o));
  }

  // Maps and landmarks on the fuzz rig (64 vertices).
  core::MarkerMap map;
  for (int m = 0; m < 16; ++m) {
    map.markers.push_back(take.markerNames[m]);
    map.vertices.push_back((std::stoi(take.markerNames[m].substr(1)) + (m % 2)) % 64);
  }
  seed("map_csv", "lattice.csv", core::markerMapCsvText(map));
  seed("map_csv", "comment_quotes.csv", "# map\nmarker,vertex\n\"v9\",9\nv11, 12\r\nv13,13\n");
  seed("landmarks", "by_vertex.csv", "marker,vertex\nv9,9\nv13,13\nv41,41\nv45,45\n");
  seed("landmarks", "by_landmark.csv", "# corners\nmarker,landmark,comment\nv9,0,left\nv13,1,right\nv41,2\nv45,3\n");
  seed("landmark_json", "vertex_indices.json",
       "{\"idx_to_landmark_verts\": [9, 13, 41, 45, 27, 0, 7, 56, 63, 36], \"other\": {\"x\": [1, 2]}}\n");

  // Solver options.
  for (const char* p : {"baseline.json", "paper.json", "smooth.json"})
    seed("preset", p, slurp(fs::path(BLENDMAP_SOURCE_DIR) / "assets" / "presets" / p));
  seed("preset", "many_options.json",
       "{\"solver\": \"sets\", \"set-size\": 2, \"refit\": true, \"graph\": \"knn\", \"k\": 3, \"damping\": 0.5,\n"
       " \"cold-start\": true, \"weights\": \"box\", \"holdout\": 4, \"blend\": \"per-pose\"}\n");
#ifdef BLENDMAP_FUZZ_HAS_STUDIO
  {
    studio::Session s;
    seed("session", "demo.json", studio::sessionToJson(s, "").dump() + "\n");
    s.source.demo = false;
    s.source.rig = "/data/rig";
    s.source.take = "/data/take.csv";
    s.source.map = "/data/map.csv";
    s.source.mapEdits = {{"v9", 10}, {"v11", 12}};
    s.source.stableMarkers = {"v9", "v11", "v13"};
    s.source.neutralFrame = 10;
    s.params.solver = core::SolverKind::Independent;
    s.params.ks = 0.3;
    s.playback.frame = 2;
    seed("session", "files.json", studio::sessionToJson(s, "").dump() + "\n");
  }
#endif

  // Curves and caches.
  seed("livelink", "small.csv",
       liveLinkSmall({"00:00:01:00.000", "00:00:01:01.000", "00:00:01:02.500", "00:00:01:04.000", "00:00:01:05.000"}));
  seed("livelink", "full_header.csv",
       std::string(kLiveLinkHeader) + liveLinkRow("12:30:05:10.125", 0.5) + liveLinkRow("12:30:05:11.125", 0.6));
  seed("pc2", "small.pc2", pc2(5, 3, true));
  seed("pc2", "one_point.pc2", pc2(1, 1, true));
}

void regressions() {
  // 1. One coordinate of 1e20 in each take format: accepted, it crashed the default BP solve.
  // The writers refuse such a take (Take::validate), so the files are written with a stand-in and patched.
  const core::Take absurd = makeTake(16, 4, kStandIn);
  regression("take_csv", "coordinate_1e20.csv", withAbsurdText(takeCsv(absurd), kAbsurdFixed));
  regression("take_trc", "coordinate_1e20.trc", withAbsurdText(takeTrc(absurd), kAbsurdFixed));
  regression("take_maya", "coordinate_1e20.ma", withAbsurdText(takeMaya(makeTake(8, 4, kStandIn)), "1e+20"));
  test::C3dWriteOptions absurdScale;
  absurdScale.scale = 1e20 / 32000;  // what the writer derives from the largest coordinate
  regression("take_c3d", "coordinate_1e20.c3d", withAbsurdFloat(takeC3d(absurd, absurdScale)));
  // 2. POINT:USED stored as a float of 2^62: the frame size wrapped to 0 (SIGFPE).
  regression("take_c3d", "point_used_float_2pow62.c3d", c3dWithFloatUsed(4.611686018427387904e18f));
  // 3. PC2 points = samples = 2^31 - 1: a signed product overflowed past the size check (51 GB asked for).
  regression("pc2", "header_2pow31_minus1.pc2", pc2(2147483647, 2147483647, false));
  // 4. Live Link timecodes: a 9999-hour jump (double -> int overflow), a 99-hour jump (10 GB), a negative hour.
  regression("livelink", "jump_9999_hours.csv",
             std::string(kLiveLinkHeader) + liveLinkRow("00:00:00:00.000", 0.1) + liveLinkRow("9999:00:00:00.000", 1));
  regression("livelink", "jump_99_hours.csv",
             std::string(kLiveLinkHeader) + liveLinkRow("00:00:00:00.000", 0.1) + liveLinkRow("99:00:00:00.000", 1));
  regression("livelink", "negative_hour.csv",
             std::string(kLiveLinkHeader) + liveLinkRow("-5:00:00:00.000", 0.1) + liveLinkRow("00:00:00:01.000", 1));
  // 5. A landmark vertex of 1e20 in ICT-FaceKit's vertex_indices.json: the cast overflowed.
  regression("landmark_json", "vertex_1e20.json", "{\"idx_to_landmark_verts\": [9, 1e20, 41, 45]}\n");
  regression("landmarks", "vertex_1e20.csv", "marker,vertex\nv9,9\nv13,1e20\nv41,41\nv45,100000000000000000000\n");
  // 6. 13 samples at frame 0 and one at frame 9,999,999: every frame between was allocated.
  {
    std::string csv = "frame,marker,x,y,z\n";
    for (int m = 0; m < 13; ++m) csv += "0,m" + std::to_string(m) + "," + std::to_string(m) + ",0.5,1\n";
    csv += "9999999,m0,0,0.5,1\n";
    regression("take_csv", "frames_0_and_9999999.csv", csv);
  }
  // 7. `v nan nan nan` in a neutral was accepted; a self-referencing symlink in a rig folder.
  regression("obj", "vertex_nan.obj", "v nan nan nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  regression("rig_folder", "neutral_vertex_nan.txt",
             fuzz::packRigFolder({{"neutral.obj", "v nan nan nan\n" + gridObj(3, 0.0).substr(12), ""},
                                  {"a.obj", "v 0 0 0\n" + gridObj(3, 0.3).substr(12), ""}}));
  regression("rig_folder", "self_symlink.txt",
             fuzz::packRigFolder({{"neutral.obj", gridObj(3, 0.0), ""}, {"loop.obj", "", "loop.obj"}}));
  // 8. Values that must name their file: a corrupt map row, a bad preset value, sessions with a section of the wrong
  //    type or absurd solver values (k_s -1, damping 5).
  regression("map_csv", "corrupt_row.csv", "marker,vertex\nv9,9\nv11,eleven\n");
  regression("preset", "bad_value.json", "{\"ks\": \"lots\", \"damping\": 5}\n");
  regression("session", "document_is_a_string.json",
             "{\"format\": \"blendmap-studio session\", \"version\": 1, \"document\": \"x\"}\n");
  regression("session", "absurd_params.json",
             "{\"format\": \"blendmap-studio session\", \"version\": 1, \"document\": {\"demo\": true},\n"
             " \"params\": {\"solver\": \"bp\", \"ks\": -1, \"kt\": 0.1, \"max_sweeps\": 6, \"damping\": 5}}\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: blendmap-fuzz-inputs <fuzz folder>  (writes corpus/ and regressions/ there)\n";
    return 2;
  }
  try {
    gRoot = fs::absolute(argv[1]);
    char tmpl[] = "/tmp/blendmap-fuzz-inputs-XXXXXX";
    if (!mkdtemp(tmpl)) throw core::Error("cannot create a temporary folder");
    gWork = tmpl;
    fs::current_path(gWork);
    seeds();
    regressions();
    fs::current_path(gRoot);
    fs::remove_all(gWork);
  } catch (const std::exception& e) {
    std::cerr << "blendmap-fuzz-inputs: " << e.what() << "\n";
    return 1;
  }
  std::cout << "wrote " << gRoot / "corpus"
            << " and " << gRoot / "regressions"
            << "\n";
  return 0;
}
