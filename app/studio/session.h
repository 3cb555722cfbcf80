#pragma once
// Sessions: what a user set up, saved as JSON so it reopens as it was.
//
//   { "format": "blendmap-studio session", "version": 1,
//     "document": {"demo": false, "rig": "/abs/rig", "rig_relative": "../rig", "take": ..., "map": ..., "truth": ...},
//     "params": {"solver": "bp", "ks": 0.1, "kt": 0.1, "max_sweeps": 6, "damping": 0},
//     "camera": {"target": [x, y, z], "yaw": 0, "pitch": 0, "distance": 50},
//     "view": {"mode": "compare", "coloring": "poseset", "layers": {...}, "error_scale": 0.1, ...},
//     "playback": {"frame": 120, "loop": true} }
//
// Paths are stored absolute and relative to the session file; on load a missing absolute path falls back to the
// relative one, so a project folder moved as a whole still opens. Files missing both ways are reported by
// missingFiles(), and the app says so instead of failing. Recent files and the autosave live in the studio's
// config folder ($BLENDMAP_STUDIO_CONFIG, else $XDG_CONFIG_HOME/blendmap-studio, else ~/.config/blendmap-studio).

#include <string>
#include <vector>

#include "app/studio/document.h"
#include "core/retarget/retargeter.h"
#include "core/util/json.h"
#include "render/camera.h"
#include "ui/ui_state.h"

namespace blendmap::studio {

struct Session {
  DocumentSource source;
  core::SolveParams params;
  render::OrbitCamera camera;
  bool hasCamera = false;  ///< false when the file had none (then the app frames the face)
  ui::ViewState view;
  ui::PlaybackState playback;
};

/// JSON of a session; relative paths are computed against `sessionPath`'s folder (may be empty: none stored).
core::Json sessionToJson(const Session& s, const std::string& sessionPath);
/// Reads a session. Throws core::Error naming `sessionPath` and the key ("params.damping") for a malformed file: a
/// section or value of the wrong type, or a number outside its accepted range (the command line's for the solve
/// settings, core/retarget/solve_limits.h). Absent keys take their defaults; unknown keys are ignored.
Session sessionFromJson(const core::Json& j, const std::string& sessionPath);
/// Writes atomically.
void saveSessionFile(const Session& s, const std::string& path);
Session loadSessionFile(const std::string& path);
/// "rig /data/ict (missing)" lines for each file of the source that does not exist; empty when all are there.
std::vector<std::string> missingFiles(const DocumentSource& source);

/// The studio's config folder (created on first write).
std::string configDir();

/// Most recent first, without duplicates, at most `capacity`; persisted in a small JSON file.
class RecentFiles {
 public:
  explicit RecentFiles(std::string file = "", size_t capacity = 12);
  void add(const std::string& path);
  const std::vector<std::string>& list() const { return paths_; }
  /// Writes the list (no-op without a file); failures are ignored (recent files are a convenience).
  void save() const;

 private:
  std::string file_;
  size_t capacity_;
  std::vector<std::string> paths_;
};

}  // namespace blendmap::studio
