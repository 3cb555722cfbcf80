#include "app/studio/session.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/retarget/solve_limits.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace blendmap::studio {

namespace fs = std::filesystem;

namespace {
const char* kFormat = "blendmap-studio session";

std::string absolute(const std::string& p) {
  if (p.empty()) return p;
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  return ec ? p : a.lexically_normal().string();
}

void putPath(core::Json& doc, const std::string& key, const std::string& path, const std::string& sessionPath) {
  if (path.empty()) return;
  doc.set(key, absolute(path));
  if (!sessionPath.empty()) {
    std::error_code ec;
    const fs::path base = fs::absolute(sessionPath, ec).parent_path();
    const fs::path rel = fs::path(absolute(path)).lexically_relative(base);
    if (!rel.empty()) doc.set(key + "_relative", rel.string());
  }
}

std::string numberText(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}
std::string quoted(const std::string& path) {
  return "\"" + path + "\"";
}
std::string indexed(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

double checked(double v, const std::string& quotedName, core::ValueRange range) {
  if (!range.contains(v))
    throw core::Error(quotedName + " = " + numberText(v) + " is outside the accepted range " + range.text());
  return v;
}

// What a session may hold beyond the solve settings (those use the command line's, core/retarget/solve_limits.h).
constexpr core::ValueRange kVersion{1, 1e9};
// Version 2 (issue 11): displacement "auto", cost_scale, stable_choice, neutral_frame_last. A version-1 session said
// nothing of them and was solved with the rig's neutral and the rig's cost scale, so it reopens with those.
constexpr int kSessionVersion = 2;
constexpr core::ValueRange kVertex{0, 1e9};         // a rig vertex index (the rig checks its own size on open)
constexpr core::ValueRange kCoordinate{-1e9, 1e9};  // camera target, rig units
constexpr core::ValueRange kAngle{-1e6, 1e6};       // camera yaw and pitch, radians
constexpr core::ValueRange kLength{1e-6, 1e9};      // camera distance and scene radius, rig units
constexpr core::ValueRange kErrorScale{0, 1e9};     // rig units; 0 = automatic
constexpr core::ValueRange kSelection{-1, 1e9};     // a feature or pose index, -1 = none
constexpr core::ValueRange kFrameIndex{0, 1e9};     // 0-based index into the take's frames
constexpr core::ValueRange kSpeed{0.05, 100};       // multiple of the take's frame rate

// One section of a session ("params", "view.layers", "document.map_edits[2]"). A session is user input like a
// command line: a section of the wrong type is an error, not a silent default, every error names the key, and
// numbers must lie in their accepted range. Absent keys (and nulls) give the fallback.
class Section {
 public:
  /// `j` null: the section is absent. Otherwise it must be an object.
  Section(const core::Json* j, std::string path) : j_(j), path_(std::move(path)) {
    if (j_) j_->asObject(quoted(path_.empty() ? "session" : path_));
  }
  explicit operator bool() const { return j_ != nullptr; }
  std::string path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string name(const std::string& key) const { return quoted(path(key)); }

  Section section(const std::string& key) const { return Section(find(key), path(key)); }
  double number(const std::string& key, double fallback, core::ValueRange range) const {
    const core::Json* v = find(key);
    return v ? checked(v->asNumber(name(key)), name(key), range) : fallback;
  }
  /// A whole number in `range` (which lies within int); `required`: absent is an error.
  int integer(const std::string& key, int fallback, core::ValueRange range, bool required = false) const {
    const core::Json* v = find(key);
    if (!v) {
      if (required) throw core::Error(name(key) + " is missing");
      return fallback;
    }
    const double x = checked(v->asNumber(name(key)), name(key), range);
    if (x != std::floor(x)) throw core::Error(name(key) + " = " + numberText(x) + " should be a whole number");
    return static_cast<int>(x);
  }
  std::string string(const std::string& key, const std::string& fallback) const {
    const core::Json* v = find(key);
    return v ? v->asString(name(key)) : fallback;
  }
  bool flag(const std::string& key, bool fallback) const {
    const core::Json* v = find(key);
    return v ? v->asBool(name(key)) : fallback;
  }
  /// The array at key (checked to be one), or null when absent.
  const core::Json* array(const std::string& key) const {
    const core::Json* v = find(key);
    if (v) v->asArray(name(key));
    return v;
  }

 private:
  const core::Json* find(const std::string& key) const {
    const core::Json* v = j_ ? j_->find(key) : nullptr;
    return v && !v->isNull() ? v : nullptr;
  }
  const core::Json* j_;
  std::string path_;
};

std::string getPath(const Section& doc, const std::string& key, const std::string& sessionPath) {
  const std::string abs = doc.string(key, "");
  if (abs.empty()) return abs;
  std::error_code ec;
  if (fs::exists(abs, ec)) return abs;
  const std::string rel = doc.string(key + "_relative", "");
  if (!rel.empty() && !sessionPath.empty()) {
    const fs::path candidate = (fs::absolute(sessionPath, ec).parent_path() / rel).lexically_normal();
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  return abs;  // still missing: missingFiles() reports it
}

core::Json vec3(const Eigen::Vector3f& v) {
  core::Json a = core::Json::array();
  a.push(double(v.x()));
  a.push(double(v.y()));
  a.push(double(v.z()));
  return a;
}
}  // namespace

core::Json sessionToJson(const Session& s, const std::string& sessionPath) {
  core::Json j = core::Json::object();
  j.set("format", kFormat);
  j.set("version", kSessionVersion);
  core::Json doc = core::Json::object();
  doc.set("demo", s.source.demo);
  doc.set("displacement", core::kDisplacementReferenceNames.str(s.source.displacement));
  doc.set("stable_choice", core::kStableChoiceNames.str(s.source.stableChoice));
  doc.set("cost_scale", core::kCostScaleNames.str(s.source.costScale));
  if (!s.source.demo) {
    putPath(doc, "rig", s.source.rig, sessionPath);
    putPath(doc, "take", s.source.take, sessionPath);
    putPath(doc, "map", s.source.map, sessionPath);
    putPath(doc, "truth", s.source.truth, sessionPath);
    doc.set("fps", s.source.fps);
    if (!s.source.stableMarkers.empty()) {
      core::Json st = core::Json::array();
      for (const auto& m : s.source.stableMarkers) st.push(m);
      doc.set("stable", st);
    }
    if (s.source.neutralFrame >= 0) doc.set("neutral_frame", s.source.neutralFrame);
    if (s.source.neutralFrameLast >= 0) doc.set("neutral_frame_last", s.source.neutralFrameLast);
  }
  if (!s.source.mapEdits.empty()) {
    core::Json edits = core::Json::array();
    for (const auto& [marker, vertex] : s.source.mapEdits) {
      core::Json e = core::Json::object();
      e.set("marker", marker);
      e.set("vertex", vertex);
      edits.push(e);
    }
    doc.set("map_edits", edits);
  }
  j.set("document", doc);
  core::Json p = core::Json::object();
  p.set("solver", core::solverName(s.params.solver));
  p.set("ks", s.params.ks);
  p.set("kt", s.params.kt);
  p.set("max_sweeps", s.params.bp.maxSweeps);
  p.set("damping", s.params.bp.damping);
  j.set("params", p);
  core::Json c = core::Json::object();
  c.set("target", vec3(s.camera.target));
  c.set("yaw", double(s.camera.yaw));
  c.set("pitch", double(s.camera.pitch));
  c.set("distance", double(s.camera.distance));
  c.set("scene_radius", double(s.camera.sceneRadius));
  j.set("camera", c);
  core::Json v = core::Json::object();
  v.set("mode", ui::viewModeName(s.view.mode));
  v.set("coloring", ui::coloringName(s.view.coloring));
  core::Json l = core::Json::object();
  l.set("mesh", s.view.layers.mesh);
  l.set("wireframe", s.view.layers.wireframe);
  l.set("lit", s.view.layers.lit);
  l.set("targets", s.view.layers.targets);
  l.set("reconstructed", s.view.layers.reconstructed);
  l.set("errors", s.view.layers.errors);
  v.set("layers", l);
  v.set("error_scale", s.view.errorScale);
  v.set("selected_feature", s.view.selectedFeature);
  v.set("selected_pose", s.view.selectedPose);
  v.set("show_metrics", s.view.showMetrics);
  j.set("view", v);
  core::Json pb = core::Json::object();
  pb.set("frame", s.playback.frame);
  pb.set("loop", s.playback.loop);
  pb.set("speed", s.playback.speed);
  j.set("playback", pb);
  return j;
}

Session sessionFromJson(const core::Json& j, const std::string& sessionPath) {
  namespace lim = core::limits;
  const std::string where = sessionPath.empty() ? "session" : sessionPath;
  if (!j.isObject()) throw core::Error(where + ": not a blendmap-studio session (expected a JSON object)");
  const core::Json* format = j.find("format");
  if (!format || !format->isString() || format->asString() != kFormat)
    throw core::Error(where + ": not a blendmap-studio session (its \"format\" is not \"" + kFormat + "\")");
  Session s;
  try {
    const Section top(&j, "");
    const double version = top.number("version", 1, kVersion);
    if (version > kSessionVersion)
      throw core::Error("saved by a newer blendmap-studio (version " + numberText(version) + "); update the studio");
    if (const Section d = top.section("document"); d) {
      s.source.demo = d.flag("demo", true);
      const bool v1 = version < 2;
      auto choice = [&](const char* key, const auto& names, const char* fallback) {
        const std::string text = d.string(key, fallback);
        if (!names.find(text))
          throw core::Error(d.name(key) + " must be " + core::joinNames(names.names()) + " (got \"" + text + "\")");
        return names.parse(text);
      };
      s.source.displacement = choice("displacement", core::kDisplacementReferenceNames, v1 ? "rig" : "auto");
      s.source.stableChoice = choice("stable_choice", core::kStableChoiceNames, v1 ? "rig" : "auto");
      s.source.costScale = choice("cost_scale", core::kCostScaleNames, v1 ? "rig" : "take");
      if (!s.source.demo) {
        s.source.rig = getPath(d, "rig", sessionPath);
        s.source.take = getPath(d, "take", sessionPath);
        s.source.map = getPath(d, "map", sessionPath);
        s.source.truth = getPath(d, "truth", sessionPath);
        s.source.fps = d.number("fps", 60.0, lim::kFps);
        if (const core::Json* st = d.array("stable"))
          for (size_t i = 0; i < st->size(); ++i)
            s.source.stableMarkers.push_back(st->asArray()[i].asString(quoted(indexed(d.path("stable"), i))));
        s.source.neutralFrame = d.integer("neutral_frame", -1, lim::kFrameNumber);
        s.source.neutralFrameLast = d.integer("neutral_frame_last", -1, lim::kFrameNumber);
      }
      if (const core::Json* edits = d.array("map_edits"))
        for (size_t i = 0; i < edits->size(); ++i) {
          const Section e(&edits->asArray()[i], indexed(d.path("map_edits"), i));
          const std::string marker = e.string("marker", "");
          if (marker.empty()) throw core::Error(e.name("marker") + " is missing (a map edit names its marker)");
          s.source.mapEdits.emplace_back(marker, e.integer("vertex", -1, kVertex, true));
        }
    }
    if (const Section p = top.section("params"); p) {
      s.params.solver = core::parseSolverKind(p.string("solver", "bp"));
      s.params.ks = p.number("ks", s.params.ks, lim::kKs);
      s.params.kt = p.number("kt", s.params.kt, lim::kKt);
      s.params.bp.maxSweeps = p.integer("max_sweeps", s.params.bp.maxSweeps, lim::kMaxSweeps);
      s.params.bp.damping = p.number("damping", s.params.bp.damping, lim::kDamping);
    }
    if (const Section c = top.section("camera"); c) {
      s.hasCamera = true;
      if (const core::Json* t = c.array("target")) {
        if (t->size() != 3)
          throw core::Error(c.name("target") + " should hold 3 numbers (x, y, z), not " + std::to_string(t->size()));
        for (size_t k = 0; k < 3; ++k) {
          const std::string name = quoted(indexed(c.path("target"), k));
          s.camera.target[static_cast<int>(k)] =
              static_cast<float>(checked(t->asArray()[k].asNumber(name), name, kCoordinate));
        }
      }
      s.camera.yaw = static_cast<float>(c.number("yaw", 0, kAngle));
      s.camera.pitch = static_cast<float>(c.number("pitch", 0, kAngle));
      s.camera.distance = static_cast<float>(c.number("distance", s.camera.distance, kLength));
      s.camera.sceneRadius = static_cast<float>(c.number("scene_radius", s.camera.sceneRadius, kLength));
    }
    if (const Section v = top.section("view"); v) {
      std::string err;
      if (!ui::parseViewMode(v.string("mode", "bp"), s.view.mode, &err)) throw core::Error(v.name("mode") + ": " + err);
      if (!ui::parseColoring(v.string("coloring", "poseset"), s.view.coloring, &err))
        throw core::Error(v.name("coloring") + ": " + err);
      if (const Section l = v.section("layers"); l) {
        s.view.layers.mesh = l.flag("mesh", true);
        s.view.layers.wireframe = l.flag("wireframe", false);
        s.view.layers.lit = l.flag("lit", true);
        s.view.layers.targets = l.flag("targets", true);
        s.view.layers.reconstructed = l.flag("reconstructed", true);
        s.view.layers.errors = l.flag("errors", true);
      }
      s.view.errorScale = v.number("error_scale", s.view.errorScale, kErrorScale);
      s.view.selectedFeature = v.integer("selected_feature", -1, kSelection);
      s.view.selectedPose = v.integer("selected_pose", -1, kSelection);
      s.view.showMetrics = v.flag("show_metrics", true);
    }
    if (const Section pb = top.section("playback"); pb) {
      s.playback.frame = pb.integer("frame", 0, kFrameIndex);
      s.playback.loop = pb.flag("loop", true);
      s.playback.speed = pb.number("speed", 1.0, kSpeed);
    }
  } catch (const core::Error& e) {
    throw core::Error(where + ": " + e.what());
  }
  return s;
}

void saveSessionFile(const Session& s, const std::string& path) {
  core::writeFileAtomic(path, sessionToJson(s, path).dump() + "\n");
}

Session loadSessionFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw core::Error(path + ": the session file does not exist");
  return sessionFromJson(core::Json::parseFile(path), path);
}

std::vector<std::string> missingFiles(const DocumentSource& source) {
  std::vector<std::string> out;
  if (source.demo) return out;
  auto check = [&](const std::string& what, const std::string& p, bool required) {
    std::error_code ec;
    if (p.empty()) {
      if (required) out.push_back(what + " (none given)");
      return;
    }
    if (!fs::exists(p, ec)) out.push_back(what + " " + p);
  };
  check("rig", source.rig, true);
  check("take", source.take, true);
  check("map", source.map, false);
  check("truth", source.truth, false);
  return out;
}

std::string configDir() {
  if (const char* e = std::getenv("BLENDMAP_STUDIO_CONFIG"); e && *e) return e;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return (fs::path(x) / "blendmap-studio").string();
  if (const char* h = std::getenv("HOME"); h && *h) return (fs::path(h) / ".config" / "blendmap-studio").string();
  return (fs::temp_directory_path() / "blendmap-studio").string();
}

RecentFiles::RecentFiles(std::string file, size_t capacity) : file_(std::move(file)), capacity_(capacity) {
  if (file_.empty()) return;
  try {
    std::error_code ec;
    if (!fs::exists(file_, ec)) return;
    core::Json j = core::Json::parseFile(file_);
    if (const core::Json* a = j.find("recent"); a && a->isArray())
      for (const core::Json& p : a->asArray())
        if (p.isString() && paths_.size() < capacity_) paths_.push_back(p.asString());
  } catch (const std::exception&) {
    paths_.clear();  // a damaged list is not worth an error
  }
}

void RecentFiles::add(const std::string& path) {
  const std::string p = absolute(path);
  paths_.erase(std::remove(paths_.begin(), paths_.end(), p), paths_.end());
  paths_.insert(paths_.begin(), p);
  if (paths_.size() > capacity_) paths_.resize(capacity_);
}

void RecentFiles::save() const {
  if (file_.empty()) return;
  try {
    std::error_code ec;
    fs::create_directories(fs::path(file_).parent_path(), ec);
    core::Json j = core::Json::object();
    core::Json a = core::Json::array();
    for (const auto& p : paths_) a.push(p);
    j.set("recent", a);
    core::writeFileAtomic(file_, j.dump() + "\n");
  } catch (const std::exception&) {
  }
}

}  // namespace blendmap::studio
