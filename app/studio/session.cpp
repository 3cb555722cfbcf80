#include "app/studio/session.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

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

std::string getPath(const core::Json& doc, const std::string& key, const std::string& sessionPath) {
  const std::string abs = doc.stringOr(key, "");
  if (abs.empty()) return abs;
  std::error_code ec;
  if (fs::exists(abs, ec)) return abs;
  const std::string rel = doc.stringOr(key + "_relative", "");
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
  j.set("version", 1);
  core::Json doc = core::Json::object();
  doc.set("demo", s.source.demo);
  if (!s.source.demo) {
    putPath(doc, "rig", s.source.rig, sessionPath);
    putPath(doc, "take", s.source.take, sessionPath);
    putPath(doc, "map", s.source.map, sessionPath);
    putPath(doc, "truth", s.source.truth, sessionPath);
    doc.set("fps", s.source.fps);
    if (s.source.takeDisplacement) doc.set("displacement", "take");
    if (!s.source.stableMarkers.empty()) {
      core::Json st = core::Json::array();
      for (const auto& m : s.source.stableMarkers) st.push(m);
      doc.set("stable", st);
    }
    if (s.source.neutralFrame >= 0) doc.set("neutral_frame", s.source.neutralFrame);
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
  const std::string where = sessionPath.empty() ? "session" : sessionPath;
  if (!j.isObject()) throw core::Error(where + ": not a blendmap-studio session (expected a JSON object)");
  if (j.stringOr("format", "") != kFormat)
    throw core::Error(where + ": not a blendmap-studio session (its \"format\" is not \"" + kFormat + "\")");
  if (j.numberOr("version", 1) > 1)
    throw core::Error(where + ": saved by a newer blendmap-studio (version " +
                      std::to_string(int(j.numberOr("version", 1))) + "); update the studio");
  Session s;
  try {
    if (const core::Json* d = j.find("document")) {
      s.source.demo = d->boolOr("demo", true);
      if (!s.source.demo) {
        s.source.rig = getPath(*d, "rig", sessionPath);
        s.source.take = getPath(*d, "take", sessionPath);
        s.source.map = getPath(*d, "map", sessionPath);
        s.source.truth = getPath(*d, "truth", sessionPath);
        s.source.fps = d->numberOr("fps", 60.0);
        s.source.takeDisplacement = d->stringOr("displacement", "rig") == "take";
        if (const core::Json* st = d->find("stable"); st && st->isArray())
          for (const core::Json& m : st->asArray()) s.source.stableMarkers.push_back(m.asString());
        s.source.neutralFrame = static_cast<int>(d->numberOr("neutral_frame", -1));
      }
      if (const core::Json* edits = d->find("map_edits"); edits && edits->isArray())
        for (const core::Json& e : edits->asArray())
          s.source.mapEdits.emplace_back(e.stringOr("marker", ""), static_cast<int>(e.numberOr("vertex", -1)));
    }
    if (const core::Json* p = j.find("params")) {
      s.params.solver = core::parseSolverKind(p->stringOr("solver", "bp"));
      s.params.ks = p->numberOr("ks", s.params.ks);
      s.params.kt = p->numberOr("kt", s.params.kt);
      s.params.bp.maxSweeps = static_cast<int>(p->numberOr("max_sweeps", s.params.bp.maxSweeps));
      s.params.bp.damping = p->numberOr("damping", s.params.bp.damping);
    }
    if (const core::Json* c = j.find("camera")) {
      s.hasCamera = true;
      if (const core::Json* t = c->find("target"); t && t->isArray() && t->size() == 3)
        for (int k = 0; k < 3; ++k) s.camera.target[k] = static_cast<float>(t->asArray()[k].asNumber("camera target"));
      s.camera.yaw = static_cast<float>(c->numberOr("yaw", 0));
      s.camera.pitch = static_cast<float>(c->numberOr("pitch", 0));
      s.camera.distance = static_cast<float>(c->numberOr("distance", s.camera.distance));
      s.camera.sceneRadius = static_cast<float>(c->numberOr("scene_radius", s.camera.sceneRadius));
    }
    if (const core::Json* v = j.find("view")) {
      if (!ui::parseViewMode(v->stringOr("mode", "bp"), s.view.mode))
        throw core::Error("unknown view mode '" + v->stringOr("mode", "") + "'");
      std::string err;
      if (!ui::parseColoring(v->stringOr("coloring", "poseset"), s.view.coloring, &err)) throw core::Error(err);
      if (const core::Json* l = v->find("layers")) {
        s.view.layers.mesh = l->boolOr("mesh", true);
        s.view.layers.wireframe = l->boolOr("wireframe", false);
        s.view.layers.lit = l->boolOr("lit", true);
        s.view.layers.targets = l->boolOr("targets", true);
        s.view.layers.reconstructed = l->boolOr("reconstructed", true);
        s.view.layers.errors = l->boolOr("errors", true);
      }
      s.view.errorScale = v->numberOr("error_scale", s.view.errorScale);
      s.view.selectedFeature = static_cast<int>(v->numberOr("selected_feature", -1));
      s.view.selectedPose = static_cast<int>(v->numberOr("selected_pose", -1));
      s.view.showMetrics = v->boolOr("show_metrics", true);
    }
    if (const core::Json* pb = j.find("playback")) {
      s.playback.frame = static_cast<int>(pb->numberOr("frame", 0));
      s.playback.loop = pb->boolOr("loop", true);
      s.playback.speed = pb->numberOr("speed", 1.0);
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
