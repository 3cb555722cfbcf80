#include "fuzz/fuzz_checks.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <system_error>

#include <CLI/CLI.hpp>

#include "app/cli/solve_options.h"
#include "app/options/command_line.h"
#include "app/options/option_spec.h"
#include "core/align/map_fit.h"
#include "core/formats/livelink.h"
#include "core/formats/marker_map.h"
#include "core/formats/obj_mesh.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_cache.h"
#include "core/formats/rig_io.h"
#include "core/formats/take_c3d.h"
#include "core/formats/take_io.h"
#include "core/formats/take_maya.h"
#include "core/pipeline/pipeline.h"
#include "core/retarget/retargeter.h"
#include "core/util/error.h"
#include "core/util/json.h"
#ifdef BLENDMAP_FUZZ_HAS_STUDIO
#include "app/studio/session.h"
#endif

namespace blendmap::fuzz {

namespace fs = std::filesystem;
using core::Error;

namespace {

// A 3 x 3 grid OBJ (four quads) whose centre vertex is raised by `bump`: a neutral (0) and poses of a tiny rig.
std::string gridObj(double bump) {
  std::string s;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      s += "v " + std::to_string(c) + " " + std::to_string(r) + " " + std::to_string(r * c == 1 ? bump : 0.0) + "\n";
  return s + "f 1 2 5 4\nf 2 3 6 5\nf 4 5 8 7\nf 5 6 9 8\n";
}

// One scratch folder per process (the regression test and several fuzzers may run at once), removed at exit. Under
// $TMPDIR when set, else /dev/shm (a fuzzer writes every input: memory is faster than a disk), else /tmp.
class Scratch {
 public:
  Scratch() {
    std::string base = "/tmp";
    if (const char* t = std::getenv("TMPDIR"); t && *t)
      base = t;
    else if (access("/dev/shm", W_OK) == 0)
      base = "/dev/shm";
    std::string tmpl = base + "/blendmap-fuzz-XXXXXX";
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a scratch folder under " + base);
    dir_ = tmpl;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

const fs::path& scratchDir() {
  static Scratch s;
  return s.dir();
}

std::string writeBytes(const fs::path& path, std::string_view data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!out) throw std::runtime_error("cannot write the scratch file " + path.string());
  return path.string();
}

// The tiny rig of the fuzz harness in `d`: the grid neutral and two poses a and b (bump +0.5 and -0.5).
void writeGridRig(const fs::path& d) {
  writeBytes(d / "neutral.obj", gridObj(0.0));
  writeBytes(d / "a.obj", gridObj(0.5));
  writeBytes(d / "b.obj", gridObj(-0.5));
}

// The input as a file named input.<extension> in the scratch folder.
std::string inputFile(std::string_view data, const char* extension) {
  return writeBytes(scratchDir() / (std::string("input.") + extension), data);
}

// The small rig every consumer runs on: an 8 x 8 grid of quads, gently curved, with four poses named like ARKit
// curves bound to a rig (so Live Link channels find them), each a smooth bump in a fixed direction.
constexpr int kGrid = 8;

core::Rig makeSmallRig() {
  core::Rig rig;
  rig.source = "fuzz rig";
  rig.neutral.resize(kGrid * kGrid, 3);
  for (int r = 0; r < kGrid; ++r)
    for (int c = 0; c < kGrid; ++c) {
      const double x = c - 3.5, y = r - 3.5;
      rig.neutral.row(r * kGrid + c) << x, y, 2.0 - 0.05 * (x * x + y * y);
    }
  for (int r = 0; r + 1 < kGrid; ++r)
    for (int c = 0; c + 1 < kGrid; ++c) {
      const int v = r * kGrid + c;
      for (int k : {v, v + 1, v + 1 + kGrid, v + kGrid}) rig.faceIndices.push_back(k);
      rig.faceOffsets.push_back(static_cast<int>(rig.faceIndices.size()));
    }
  const char* names[4] = {"jawOpen", "eyeBlink_L", "eyeBlink_R", "mouthSmile_L"};
  const double cx[4] = {3.5, 1.5, 5.5, 2.0}, cy[4] = {1.5, 5.5, 5.5, 2.0};
  const double dir[4][3] = {{0, -1, 0.3}, {0, -0.5, 0}, {0, -0.5, 0}, {-0.6, 0.6, 0.2}};
  for (int p = 0; p < 4; ++p) {
    Eigen::MatrixXd d(kGrid * kGrid, 3);
    for (int r = 0; r < kGrid; ++r)
      for (int c = 0; c < kGrid; ++c) {
        const double a = std::exp(-((c - cx[p]) * (c - cx[p]) + (r - cy[p]) * (r - cy[p])) / 4.0);
        d.row(r * kGrid + c) << a * dir[p][0], a * dir[p][1], a * dir[p][2];
      }
    rig.poseNames.push_back(names[p]);
    rig.deltas.push_back(d);
  }
  return rig;
}

const core::Rig& smallRig() {
  static const core::Rig rig = makeSmallRig();
  return rig;
}

// Marker vertices on the small rig: rows and columns 1, 3, 5, 7 (16 markers).
const std::vector<int>& lattice() {
  static const std::vector<int> v = [] {
    std::vector<int> out;
    for (int r = 1; r < kGrid; r += 2)
      for (int c = 1; c < kGrid; c += 2) out.push_back(r * kGrid + c);
    return out;
  }();
  return v;
}

// Three frames of markers v<index> on the lattice, made from the rig's poses.
const core::Take& smallTake() {
  static const core::Take take = [] {
    const core::Rig& rig = smallRig();
    core::Take t;
    t.source = "fuzz take";
    for (int v : lattice()) t.markerNames.push_back("v" + std::to_string(v));
    for (int f = 0; f < 3; ++f) {
      Eigen::MatrixXd P(static_cast<Eigen::Index>(lattice().size()), 3);
      for (size_t m = 0; m < lattice().size(); ++m) {
        const int v = lattice()[m];
        Eigen::RowVector3d p = rig.neutral.row(v);
        for (int k = 0; k < rig.numPoses(); ++k) p += 0.3 * f * (k + 1) / 4.0 * rig.deltas[k].row(v);
        P.row(static_cast<Eigen::Index>(m)) = p;
      }
      t.frameNumbers.push_back(f);
      t.positions.push_back(P);
    }
    return t;
  }();
  return take;
}

// What the app does with a rig, a take and their marker vertices, on a few frames and one thread: build the
// Retargeter (alignment, graph, patches, blending), solve, blend and curve the last frame.
void solveShort(const core::Rig& rig, const core::Take& take, std::vector<int> markerVertices,
                core::RetargetSetup setup = {}, core::SolveParams params = {}) {
  setup.threads = 1;
  params.bp.threads = 1;
  core::Retargeter r(std::make_shared<const core::Rig>(rig), std::make_shared<const core::Take>(take),
                     std::move(markerVertices), setup);
  core::TakeSolution s = r.solve(params);
  if (!s.frames.empty() && s.frames.back().solved()) {
    r.blendFrame(s.frames.back());
    r.poseCurves(s.frames.back());
  }
}

// The first frames and markers of a take (a fuzzed take may be long; its first frames are what a finding needs).
core::Take crop(const core::Take& t, int maxFrames, int maxMarkers) {
  core::Take c;
  c.source = t.source;
  c.fps = t.fps;
  const int nm = std::min(t.numMarkers(), maxMarkers), nf = std::min(t.numFrames(), maxFrames);
  c.markerNames.assign(t.markerNames.begin(), t.markerNames.begin() + nm);
  for (int f = 0; f < nf; ++f) {
    c.frameNumbers.push_back(t.frameNumbers[f]);
    c.positions.push_back(t.positions[f].topRows(nm));
  }
  return c;
}

// A read take, as `blendmap retarget` would use it: validated, then solved on the small rig with each marker on a
// lattice vertex.
void solveTake(const core::Take& take) {
  take.validate();
  const core::Take c = crop(take, 4, static_cast<int>(lattice().size()));
  solveShort(smallRig(), c, std::vector<int>(lattice().begin(), lattice().begin() + c.numMarkers()));
}

// A loaded rig against a take made from it: up to nine markers spread over its vertices, a neutral frame and a
// frame at half the first pose.
void solveRig(const core::Rig& rig) {
  rig.validate(rig.source);
  const int nv = rig.numVertices();
  std::vector<int> vertices;
  for (int k = 0; k < 9 && k < nv; ++k) vertices.push_back(static_cast<int>(static_cast<long>(k) * nv / 9));
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  core::Take t;
  t.source = rig.source + " (fuzz take)";
  for (int v : vertices) t.markerNames.push_back("v" + std::to_string(v));
  for (int f = 0; f < 2; ++f) {
    Eigen::MatrixXd P(static_cast<Eigen::Index>(vertices.size()), 3);
    for (size_t m = 0; m < vertices.size(); ++m) {
      Eigen::RowVector3d p = rig.neutral.row(vertices[m]);
      if (f == 1 && rig.numPoses() > 0) p += 0.5 * rig.deltas[0].row(vertices[m]);
      P.row(static_cast<Eigen::Index>(m)) = p;
    }
    t.frameNumbers.push_back(f);
    t.positions.push_back(P);
  }
  solveShort(rig, t, vertices);
}

void checkObj(std::string_view data) {
  const core::ObjMesh m = core::readObj(inputFile(data, "obj"));
  core::buildMeshTopology(m.vertices, m.faceOffsets, m.faceIndices);
}

void clearFolder(const fs::path& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
}

void checkRigFolder(std::string_view data) {
  const fs::path dir = scratchDir() / "rig";
  clearFolder(dir);
  for (const PackedFile& f : unpackRigFolder(data)) {
    // A later entry of the same name replaces an earlier one; without the removal a file would be written through
    // an earlier symlink of that name into wherever it points (the fuzzer found that: a harness error, not ours).
    std::error_code ec;
    fs::remove(dir / f.name, ec);
    if (f.linkTarget.empty()) {
      writeBytes(dir / f.name, f.text);
    } else {
      fs::create_symlink(f.linkTarget, dir / f.name, ec);
    }
  }
  core::RigLoadOptions options;
  options.threads = 1;
  solveRig(core::loadRig(dir.string(), options));
}

}  // namespace

std::string rigCacheFuzzRig() {
  static const std::string dir = [] {
    const fs::path d = scratchDir() / "cache_rig";
    fs::create_directories(d);
    writeGridRig(d);
    return d.string();
  }();
  return dir;
}

namespace {

// A cache entry is untrusted input: whatever its bytes, loading through the cache gives the parsed rig.
void checkRigCache(std::string_view data) {
  const std::string rig = rigCacheFuzzRig();
  const fs::path cache = scratchDir() / "rig_cache";
  clearFolder(cache);
  writeBytes(cache / ("rig-" + core::rigContentKey(rig) + ".bin"), std::string(data));
  core::RigLoadOptions options;
  options.threads = 1;
  const core::Rig cached = core::loadRigCached(rig, options, core::RigCacheOptions{cache.string(), ""});
  const core::Rig parsed = core::loadRig(rig, options);
  bool same = cached.poseNames == parsed.poseNames && cached.neutralName == parsed.neutralName &&
              cached.neutral.rows() == parsed.neutral.rows() && cached.faceOffsets == parsed.faceOffsets &&
              cached.faceIndices == parsed.faceIndices && (cached.neutral.array() == parsed.neutral.array()).all();
  for (size_t p = 0; same && p < parsed.deltas.size(); ++p)
    same = (cached.deltas[p].array() == parsed.deltas[p].array()).all();
  if (!same) throw std::logic_error("the rig cache returned a rig that differs from the parsed one");
  solveRig(cached);
}

// The OBJs a fuzzed manifest may name: a 3 x 3 grid neutral and two poses (and a mesh of another size).
const fs::path& manifestFolder() {
  static const fs::path dir = [] {
    const fs::path d = scratchDir() / "manifest";
    fs::create_directories(d);
    writeGridRig(d);
    writeBytes(d / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    return d;
  }();
  return dir;
}

void checkRigJson(std::string_view data) {
  const std::string path = writeBytes(manifestFolder() / "rig.json", data);
  core::RigLoadOptions options;
  options.threads = 1;
  solveRig(core::loadRig(path, options));
}

void checkTakeCsv(std::string_view data) {
  solveTake(core::readTakeCsv(inputFile(data, "csv")));
}
void checkTakeTrc(std::string_view data) {
  solveTake(core::readTakeTrc(inputFile(data, "trc")));
}
void checkTakeMaya(std::string_view data) {
  solveTake(core::readTakeMaya(inputFile(data, "ma")));
}
void checkTakeC3d(std::string_view data) {
  solveTake(core::readTakeC3d(inputFile(data, "c3d")));
}

void checkMapCsv(std::string_view data) {
  const int nv = smallRig().numVertices();
  const core::MarkerMap map = core::readMarkerMap(inputFile(data, "csv"), nv);
  core::markerMapCsvText(map);
  solveShort(smallRig(), smallTake(), core::resolveMarkerVertices(smallTake(), &map, nv));
}

void checkPreset(std::string_view data) {
  const std::string path = inputFile(data, "json");
  // Exactly what `blendmap retarget --preset <file>` declares and reads.
  CLI::App a("fuzz", "blendmap retarget");
  core::RetargetJob job;
  std::string paths[5];  // declared so a preset naming them parses as in `retarget`; the fuzz solve ignores them
  int k = 0;
  for (const char* name : {"rig", "take", "map", "truth", "out"})
    app::options::add(a, app::options::TextOption{name, "PATH", ""}, paths[k++]);
  bool quiet = false;
  app::options::add(a, app::options::FlagOption{"quiet", ""}, quiet);
  app::SolveOptionValues values;
  app::declareSolveOptions(a, values);
  app::options::parseCommandLine(a, {"--preset", path});
  app::readSolveOptions(a, values, job);
  if (job.holdout > 0) job.setup.excludedMarkers = core::holdoutMarkers(smallTake().numMarkers(), job.holdout);
  solveShort(smallRig(), smallTake(), lattice(), job.setup, job.params);
}

#ifdef BLENDMAP_FUZZ_HAS_STUDIO
void checkSession(std::string_view data) {
  // As loadSessionFile: parse, then read the session; then what the studio does with it (the missing-files check,
  // autosave writes it back, the scheduler solves with its parameters).
  const std::string path = inputFile(data, "json");
  const studio::Session s = studio::sessionFromJson(core::Json::parse(std::string(data), path), path);
  studio::missingFiles(s.source);
  studio::sessionToJson(s, path).dump();
  solveShort(smallRig(), smallTake(), lattice(), s.source.applyTo({}), s.params);
}
#endif

void checkLiveLink(std::string_view data) {
  const core::LiveLinkTake t = core::readLiveLinkCsv(inputFile(data, "csv"), 60.0);
  core::bindLiveLink(t, smallRig());
}

void checkPc2(std::string_view data) {
  const std::string path = inputFile(data, "pc2");
  core::readPc2Header(path);
  core::Pc2Header h;
  core::readPc2(path, &h);
}

// Landmark vertices as ICT-FaceKit numbers them would be in the hundreds; on the small rig, ten of its vertices.
const std::vector<int> kLandmarkVertices = {9, 13, 41, 45, 27, 0, 7, 56, 63, 36};

void fitLandmarks(const std::vector<core::MapLandmark>& landmarks) {
  core::MapFitOptions o;
  o.landmarks = landmarks;
  o.refineIterations = 2;
  core::fitMarkerMap(smallTake(), smallRig(), o);
}

void checkLandmarks(std::string_view data) {
  fitLandmarks(core::readMapLandmarks(inputFile(data, "csv"), kLandmarkVertices, smallRig().numVertices()));
}

void checkLandmarkJson(std::string_view data) {
  const std::vector<int> vertices = core::readIctLandmarkVertices(inputFile(data, "json"));
  const std::string list = writeBytes(scratchDir() / "landmarks.csv", "marker,landmark\nv9,0\nv13,1\nv41,2\nv45,3\n");
  fitLandmarks(core::readMapLandmarks(list, vertices, smallRig().numVertices()));
}

std::string cleanName(std::string_view raw) {
  std::string out;
  for (char ch : raw) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.';
    if (ok) out += ch;
    if (out.size() == 64) break;
  }
  while (!out.empty() && out[0] == '.') out.erase(0, 1);
  return out.empty() ? "unnamed.obj" : out;
}

}  // namespace

std::vector<PackedFile> unpackRigFolder(std::string_view data) {
  std::vector<PackedFile> files;
  PackedFile* current = nullptr;
  size_t pos = 0;
  while (pos < data.size()) {
    size_t end = data.find('\n', pos);
    const size_t next = end == std::string_view::npos ? data.size() : end + 1;
    const std::string_view line = data.substr(pos, next - pos);
    const std::string_view body = line.substr(0, line.find_first_of("\r\n"));
    auto starts = [&](std::string_view p) { return body.substr(0, p.size()) == p; };
    if ((starts("#file ") || starts("#link ")) && files.size() < 16) {
      PackedFile f;
      const std::string_view rest = body.substr(6);
      if (starts("#file ")) {
        f.name = cleanName(rest);
      } else {
        const size_t space = rest.find(' ');
        f.name = cleanName(rest.substr(0, space));
        f.linkTarget = cleanName(space == std::string_view::npos ? rest : rest.substr(space + 1));
      }
      files.push_back(std::move(f));
      current = files.back().linkTarget.empty() ? &files.back() : nullptr;
    } else {
      if (files.empty()) {
        files.push_back({"neutral.obj", "", ""});
        current = &files.back();
      }
      if (current) current->text.append(line);
    }
    pos = next;
  }
  if (files.empty()) files.push_back({"neutral.obj", "", ""});
  return files;
}

std::string packRigFolder(const std::vector<PackedFile>& files) {
  std::string out;
  for (const PackedFile& f : files) {
    if (f.linkTarget.empty()) {
      out += "#file " + f.name + "\n" + f.text;
      if (!f.text.empty() && f.text.back() != '\n') out += '\n';
    } else {
      out += "#link " + f.name + " " + f.linkTarget + "\n";
    }
  }
  return out;
}

const std::vector<FuzzTarget>& fuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"obj", "obj", checkObj},
      {"rig_folder", "txt", checkRigFolder},
      {"rig_json", "json", checkRigJson},
      {"rig_cache", "bin", checkRigCache},
      {"take_csv", "csv", checkTakeCsv},
      {"take_trc", "trc", checkTakeTrc},
      {"take_maya", "ma", checkTakeMaya},
      {"take_c3d", "c3d", checkTakeC3d},
      {"map_csv", "csv", checkMapCsv},
      {"preset", "json", checkPreset},
#ifdef BLENDMAP_FUZZ_HAS_STUDIO
      {"session", "json", checkSession},
#endif
      {"livelink", "csv", checkLiveLink},
      {"pc2", "pc2", checkPc2},
      {"landmarks", "csv", checkLandmarks},
      {"landmark_json", "json", checkLandmarkJson},
  };
  return targets;
}

const FuzzTarget* findFuzzTarget(const std::string& name) {
  for (const FuzzTarget& t : fuzzTargets())
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace blendmap::fuzz
