#pragma once
// The marker map editor (issue #4): corrections of which rig vertex a take marker sits on, made by clicking in the
// viewport, with undo, saving to a map file, and the rebuild each correction needs.
//
// A correction is recorded as an override (marker name -> vertex) in the document source's mapEdits, over the map
// file; the Retargeter for the edited map is rebuilt off the UI thread (DocumentLoader::startRebuild) while the
// viewports keep drawing the document in force. One rebuild runs at a time: an edit made meanwhile waits, and only
// the latest waiting one is built when the running one ends, so quick successive clicks cost one extra rebuild,
// not one each. "Requested" below means with every edit made so far, including those still rebuilding.

#include <optional>
#include <string>
#include <vector>

#include "app/studio/document.h"
#include "app/studio/view_slot.h"
#include "render/camera.h"
#include "ui/studio_model.h"
#include "ui/ui_state.h"

namespace blendmap::studio {

/// One map correction, for undo: take marker `marker` went from vertex `from` to vertex `to`.
struct MapEdit {
  int marker = -1;
  int from = -1, to = -1;
};

/// What an edit asks of the app.
struct MapChange {
  std::string message;                    ///< for the status line, or the error to show
  bool error = false;                     ///< nothing changed; `message` says why
  std::optional<DocumentSource> rebuild;  ///< the source to rebuild the document for (none: nothing to do)
};

class MapEditor {
 public:
  /// A fresh document: no history, nothing shown, no rebuild. `dirty` when it opened with edits that no map file
  /// holds yet (restored from a session).
  void reset(bool dirty);
  /// The edits made so far, oldest first (what Undo walks back).
  const std::vector<MapEdit>& history() const { return undo_; }
  /// The correction the overlay draws as old -> new (the last edit or undo).
  const MapEdit& shown() const { return shown_; }
  /// Edits not written to a map file.
  bool dirty() const { return dirty_; }

  /// The document source with every requested edit (`fallback` when there is no document and nothing requested).
  const DocumentSource& requestedSource(const Document* doc, const DocumentSource& fallback) const;
  /// Each take marker's vertex with every requested edit.
  std::vector<int> requestedMarkerVertices(const Document& doc) const;

  /// Re-maps take marker `marker` to rig vertex `vertex` (checked against the document).
  MapChange remap(const Document& doc, int marker, int vertex);
  /// Reverts the last edit (none: nothing to do).
  MapChange undo(const Document& doc);
  /// Writes the map with every requested edit to `path` (atomically) and makes it the document's map file, so the
  /// edits are no longer overrides. No rebuild may be running. Throws core::Error when the file cannot be written
  /// (nothing changes then).
  void save(Document& doc, const std::string& path);

  /// A rebuild is running or waiting.
  bool rebuilding() const { return running_ || queued_.has_value(); }
  /// True: start a rebuild for `source` now (it is recorded as running). False: one is running, `source` waits.
  bool beginRebuild(const DocumentSource& source);
  /// The running rebuild ended with a document. Returns the waiting source to start next, if any (the finished
  /// document is then out of date and is dropped).
  std::optional<DocumentSource> rebuildDone();
  /// The running rebuild failed: the last correction is taken back. Returns the waiting source, if any.
  std::optional<DocumentSource> rebuildFailed();
  /// A rebuild on the calling thread failed: the last correction is taken back.
  void dropLastEdit();
  /// A fresh load replaces whatever rebuild is in flight.
  void cancelRebuilds();

  /// The overlay of viewport `slot` in the map mode: a halo under the selected marker, a line to its vertex, and
  /// the last correction's old (red) and new (green) vertex. Rebuilt only when one of those changed.
  void updateOverlay(ViewSlot& slot, const Document& doc, const ui::MapEditState& state) const;
  /// The Marker map panel: markers, vertices, errors on the shown frame (first viewport), undo text, the hint, and
  /// the names drawn beside the markers visible in the first `numViews` viewports laid out in `rects`.
  void fillModel(const Document* doc, const ui::MapEditState& state, const ViewSlot* slots, int numViews,
                 const std::vector<render::ViewRect>& rects, const render::OrbitCamera& camera,
                 ui::MapEditorModel& out) const;

 private:
  std::vector<MapEdit> undo_;
  MapEdit shown_;
  std::optional<DocumentSource> queued_;  ///< the latest edit while a rebuild runs: started when it ends
  DocumentSource source_;                 ///< what the running rebuild builds
  bool running_ = false;
  bool dirty_ = false;
};

}  // namespace blendmap::studio
