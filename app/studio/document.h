#pragma once
// What the studio works on: a rig, a take, its marker map, an optional truth cache, and the Retargeter built on
// them. A Document is built whole on a worker thread (DocumentLoader) so loading ICT-FaceKit never freezes the
// window. The rig and take are immutable once loaded and shared (std::shared_ptr<const ...>) by the document, its
// Retargeter and the documents rebuilt from it after a map edit, which therefore copy neither. A Document stays put
// in memory (the viewport and scheduler refer to it), so it is only handled through std::unique_ptr.

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/formats/marker_map.h"
#include "core/formats/rig.h"
#include "core/formats/take.h"
#include "core/retarget/retargeter.h"

namespace blendmap::studio {

/// Where a document comes from: the embedded default, or files.
struct DocumentSource {
  bool demo = true;   ///< the embedded default scene (core/demo/demo_scene.h); the paths are ignored
  std::string rig;    ///< rig folder or rig.json
  std::string take;   ///< marker take (CSV, TRC, C3D, Maya ASCII)
  std::string map;    ///< marker map CSV (empty: markers named v<index>)
  std::string truth;  ///< optional truth PC2 of the same take
  double fps = 60.0;  ///< frame rate when the take does not say
  /// Map corrections made in the studio and not yet saved to a map file: marker name -> rig vertex, applied over
  /// the map file (or the embedded default's map, or the `v<index>` names). Saved in sessions so none are lost.
  std::vector<std::pair<std::string, int>> mapEdits;
  /// Alignment and cost choices that belong to the take (blendmap retarget's --displacement, --stable,
  /// --stable-choice, --neutral-frame(s), --cost-scale); the defaults decide from the data as the command line does.
  core::DisplacementReference displacement = core::DisplacementReference::Auto;
  std::vector<std::string> stableMarkers;  ///< markers that remove head motion (empty: chosen automatically)
  core::StableChoice stableChoice = core::StableChoice::Auto;  ///< how they are chosen automatically
  int neutralFrame = -1;      ///< take frame number of the neutral, or the window's first (-1: the first frame)
  int neutralFrameLast = -1;  ///< last frame number of the neutral window (-1: neutralFrame alone)
  core::CostScale costScale = core::CostScale::Take;  ///< what k_s and k_t are relative to
  bool operator==(const DocumentSource& o) const {
    return demo == o.demo && rig == o.rig && take == o.take && map == o.map && truth == o.truth && fps == o.fps &&
           mapEdits == o.mapEdits && displacement == o.displacement && stableMarkers == o.stableMarkers &&
           stableChoice == o.stableChoice && neutralFrame == o.neutralFrame && neutralFrameLast == o.neutralFrameLast &&
           costScale == o.costScale;
  }
  /// The source's alignment choices applied over `setup`.
  core::RetargetSetup applyTo(core::RetargetSetup setup) const;
  /// A short name for titles: "embedded default" or the take's file name.
  std::string displayName() const;
};

struct Document {
  /// A document of `rig` and `take` (neither null); the rest is filled by loadDocument or rebuildDocument.
  Document(std::shared_ptr<const core::Rig> rig, std::shared_ptr<const core::Take> take);

  DocumentSource source;
  const std::shared_ptr<const core::Rig> sharedRig;
  const std::shared_ptr<const core::Take> sharedTake;
  const core::Rig& rig;                 ///< *sharedRig
  const core::Take& take;               ///< *sharedTake
  core::MarkerMap fileMap;              ///< the map as its file (or the embedded default) has it
  core::MarkerMap map;                  ///< the map in force: the file's (or the default's) with source.mapEdits
  std::vector<int> fileMarkerVertices;  ///< rig vertex of each take marker as the map file (or names) says
  std::vector<int> markerVertices;      ///< rig vertex of each take marker in force (with source.mapEdits)
  std::vector<Eigen::MatrixXd> truth;   ///< per frame, #V by 3 (empty: no truth)
  /// The truth's rig curves, frames by rig poses (NaN: a pose the file lacks); empty without them. The embedded
  /// default's, or truth_curves.csv beside the take (what `blendmap demo` and `blendmap synth` write).
  Eigen::MatrixXd truthCurves;
  std::unique_ptr<core::Retargeter> retargeter;
  std::vector<int> owner;           ///< per vertex: the feature that owns it (Blender::dominantFeature)
  std::vector<int> faceVertices;    ///< the moving vertices: "the face" for legends and coverage
  std::vector<char> isFace;         ///< per vertex: 1 when in faceVertices
  std::vector<uint32_t> triangles;  ///< the rig's polygons triangulated (core/mesh/triangulation.h)
  std::vector<uint32_t> edges;      ///< the rig's polygon edges (wireframe)
  std::vector<float> vertexArea;    ///< per vertex: a third of its triangles' area on the neutral (legend coverage)
  Eigen::Vector3f center = Eigen::Vector3f::Zero();  ///< centre of the face's bounding box, rig units
  float radius = 10.0f;                              ///< half its diagonal, rig units
  double loadSeconds = 0.0;

  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;
  int numFrames() const { return take.numFrames(); }
  int numFeatures() const { return retargeter->numFeatures(); }
  const core::LabelSet& labels() const { return retargeter->labels(); }
};

/// Progress 0..1 with a stage name; return false to cancel.
using LoadProgress = std::function<bool(double, const std::string&)>;

/// Loads and sets up a document on the calling thread. Throws core::Error with a message naming the file.
std::unique_ptr<Document> loadDocument(const DocumentSource& source, const core::RetargetSetup& setup,
                                       const LoadProgress& progress = {});

/// truth_curves.csv at `path` as frames of `take` by poses of `rig` (NaN where the file has no value); empty when no
/// column names a rig pose or no row a take frame. Throws Error naming the file when it does not parse.
Eigen::MatrixXd readTruthCurves(const std::string& path, const core::Rig& rig, const core::Take& take);

/// A new document for the same rig and take with another marker map (`source.mapEdits` over `base`'s map file):
/// shares the rig and take, builds a new Retargeter and the viewport data. The truth cache is not copied (it does
/// not depend on the map); the caller moves it over from `base` (see adoptTruth). `base` is only read, so the UI
/// may keep drawing it meanwhile.
std::unique_ptr<Document> rebuildDocument(const Document& base, const DocumentSource& source,
                                          const core::RetargetSetup& setup, const LoadProgress& progress = {});

/// The rig vertex of every take marker after `edits` (marker name -> vertex) over `fileVertices`. Edits naming
/// markers the take does not have are ignored.
std::vector<int> editedMarkerVertices(const core::Take& take, const std::vector<int>& fileVertices,
                                      const std::vector<std::pair<std::string, int>>& edits);

/// Sets marker's override in `edits` to `vertex`, or drops it when `vertex` is the file's own (`fileVertex`).
void setMapOverride(std::vector<std::pair<std::string, int>>& edits, const std::string& marker, int vertex,
                    int fileVertex);

/// The map a "Save map" writes: every take marker with its vertex from `vertices` (take order), then the map file's
/// entries for markers the take does not have (so saving never drops a marker of another take).
core::MarkerMap mapToSave(const Document& doc, const std::vector<int>& vertices);

/// Loads a document on a worker thread; the UI polls it each frame.
class DocumentLoader {
 public:
  enum class State { Idle, Running, Done, Failed };
  ~DocumentLoader();
  /// Starts loading (cancelling a load in flight).
  void start(const DocumentSource& source, const core::RetargetSetup& setup);
  /// Starts rebuildDocument(base, source, setup) (cancelling a load in flight). `base` must stay alive and
  /// unchanged until the rebuild ends (the app only replaces its document through this loader).
  void startRebuild(const Document& base, const DocumentSource& source, const core::RetargetSetup& setup);
  /// The document in flight (or done) is a rebuild of another (not a fresh load).
  bool rebuilding() const { return rebuild_; }
  State state() const { return state_.load(); }
  double progress() const { return progress_.load(); }
  std::string stage() const;
  /// The loaded document once state() is Done (then Idle again).
  std::unique_ptr<Document> take();
  /// The error once state() is Failed (then Idle again).
  std::string takeError();
  void cancel();
  /// Blocks until the load in flight ends.
  void wait();

 private:
  void run(std::function<std::unique_ptr<Document>(const LoadProgress&)> work);
  std::thread thread_;
  bool rebuild_ = false;
  std::atomic<State> state_{State::Idle};
  std::atomic<double> progress_{0.0};
  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;
  std::string stage_, error_;
  std::unique_ptr<Document> result_;
};

}  // namespace blendmap::studio
