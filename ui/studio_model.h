#pragma once
// What the panels display, filled in by the app's logic (app/studio) each frame or when something changed. Plain
// data only: the panels read it and never compute it, so everything shown is testable without a window.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace blendmap::ui {

using Rgb = std::array<float, 3>;  ///< linear RGB in [0, 1]

/// Solve state of one frame on the timeline.
enum class FrameStatus : uint8_t {
  Stale,       ///< solved with earlier parameters (or not yet at all)
  Preview,     ///< the visible frame, re-solved at once with the new parameters, before the causal pass reaches it
  InProgress,  ///< the background worker is solving it
  Solved,      ///< solved causally with the current parameters
};

/// Metrics of one solver for the current frame (NaN / -1 where unknown).
struct FrameMetrics {
  bool valid = false;
  bool stale = false;      ///< solved with older parameters
  double energy = 0.0;     ///< F(T) of the frame
  double markerRms = 0.0;  ///< rig units
  double denseRms = -1.0;  ///< against the truth mesh, rig units (-1: no truth)
  int flips = 0;           ///< features whose pose set changed since the previous frame
  int poseSets = 0;        ///< distinct pose sets over the features
  int poses = 0;           ///< distinct poses
};

/// Metrics of one solver over the frames solved so far (method.md definitions).
struct TakeMetricsModel {
  int solvedFrames = 0, totalFrames = 0;
  double labelFlips = 0.0, edgeDiscontinuity = 0.0, posesPerFrame = 0.0;
  double markerRms = 0.0;
  double denseRms = -1.0, denseRmsDoNothing = -1.0;
};

/// One pose set in the legend: its colour, its poses' names, how much of the face it covers.
struct LegendEntry {
  int label = -1;
  Rgb color{0.5f, 0.5f, 0.5f};
  std::string poseA, poseB;
  double coverage = 0.0;  ///< share of the visible face's area whose owning feature uses this set
  int features = 0;       ///< features using it
};

/// What the legend counts over.
struct LegendScope {
  bool inView = false;        ///< coverage is over the face vertices visible in the viewport (false: the whole face)
  double visibleShare = 1.0;  ///< visible face area / whole face area
  int setsOnFace = 0;         ///< distinct pose sets over the whole face, visible or not
};

/// A categorical colouring's key (the flips colouring): one row per colour with what it means.
struct ColorKey {
  struct Row {
    Rgb color{0.5f, 0.5f, 0.5f};
    std::string text;
    int features = -1;  ///< features shown in this colour (-1: not counted)
  };
  bool visible = false;
  std::string title;
  std::vector<Row> rows;
};

/// Everything one solver's viewport shows beside the face.
struct SolverView {
  std::string name;  ///< "BP" or "independent"
  FrameMetrics frame;
  TakeMetricsModel take;
  std::vector<LegendEntry> legend;  ///< the sets in view, sorted by coverage, largest first
  LegendScope legendScope;
  ColorKey key;  ///< the key of a categorical colouring other than pose sets (flips)
};

/// A colour bar for continuous colourings.
struct ColorBar {
  bool visible = false;
  std::string title;            ///< e.g. "W(jawOpen)" or "error (cm)"
  double min = 0.0, max = 1.0;  ///< values at the ends
  std::vector<Rgb> colors;      ///< samples from min to max
};

/// The hovered vertex or marker.
struct InspectorModel {
  struct Alternative {
    std::string poseA, poseB;
    double dataCost = 0.0;   ///< R_i(t), normalised units
    double localCost = 0.0;  ///< R_i(t) + k_t S(t, t') + k_s sum_j S(t, t_j) with the neighbours' current sets
    bool chosen = false;
  };
  bool valid = false;
  std::string what;  ///< "vertex 1234" or "marker M012"
  int feature = -1;
  std::string marker;  ///< the feature's marker name
  std::string poseA, poseB;
  double w0 = 0, wa = 0, wb = 0;
  double error = -1.0;                    ///< the feature's marker error, rig units (-1: marker missing this frame)
  std::string solver;                     ///< which viewport was hovered
  std::vector<Alternative> alternatives;  ///< the chosen set and the best others, cheapest local cost first
};

/// A marker's name drawn in the viewport (map mode).
struct ScreenLabel {
  int view = 0;        ///< viewport index
  float x = 0, y = 0;  ///< pixels inside the viewport, from its top-left
  std::string text;
  bool highlight = false;  ///< the selected marker
};

/// The Marker map panel and its viewport overlay.
struct MapEditorModel {
  std::vector<std::string> markers;  ///< take marker names, take order
  std::vector<int> vertices;         ///< each marker's rig vertex in force (with edits, including one rebuilding)
  std::vector<int> fileVertices;     ///< each marker's vertex as the map file (or the default) has it
  std::vector<float> error;          ///< distance target marker to its vertex on the shown frame's mesh (NaN missing)
  std::vector<char> heldOut;         ///< 1: not a feature (held out)
  std::string mapPath;               ///< the map file in force ("" : the embedded default or v<index> names)
  int edited = 0;                    ///< markers whose vertex differs from the map file
  bool unsaved = false;              ///< edits not written to a map file yet
  bool canUndo = false;
  std::string undoText;  ///< what Undo would revert, e.g. "Brow_L 1234 -> 1240"
  // The last edit, drawn as old vertex -> new vertex.
  int lastMarker = -1, lastFrom = -1, lastTo = -1;
  bool rebuilding = false;  ///< a new Retargeter is being built for the edited map
  double rebuildProgress = 0.0;
  std::string rebuildStage;
  std::vector<ScreenLabel> labels;  ///< names to draw in the viewports
  std::string hint;                 ///< what the next click does
};

/// Timeline: status and plots per frame, and the background solve's progress.
struct TimelineModel {
  int numFrames = 0;
  double fps = 60.0;
  std::vector<int> frameNumbers;
  std::vector<FrameStatus> status;          ///< of the BP solve
  std::vector<float> energy, flips, error;  ///< per frame of the shown solver (NaN where unsolved)
  std::vector<float> overlayFlips;          ///< the baseline's flips per frame in the compare view (else empty)
  std::vector<int> pops;                    ///< frames where the shown solver's pose sets pop
  bool solving = false;
  double progress = 0.0;     ///< 0..1 of the background pass
  double etaSeconds = -1.0;  ///< estimate of the time left (-1: unknown)
  std::string progressText;  ///< e.g. "BP: 120/358 frames"
};

/// Curves panel: weight curves over time.
struct CurvesModel {
  std::string title;  ///< names the solver the curves are of
  std::vector<std::string> names;
  std::vector<Rgb> colors;
  std::vector<std::vector<float>> series;  ///< one per name, one value per frame (NaN where unsolved)
  std::vector<char> truth;                 ///< per series: 1 for the take's truth curve of a pose (drawn dashed)
  bool hasTruth = false;                   ///< the take has truth curves (truth_curves.csv)
};

/// What k_s and k_t are relative to (core/model/cost_scale.h): the panel shows the absolute values beside them.
struct CostScaleModel {
  std::string scale;        ///< "take", "rig" or "raw": the scale in use
  double sigma2 = 1.0;      ///< the normalisation in use, squared rig units (1 for raw)
  double rigSigma2 = 1.0;   ///< method.md's rig sigma^2, squared rig units
  double takeSigma2 = 0.0;  ///< the take's median patch motion, squared rig units
};

struct StudioModel {
  std::string documentName;  ///< "embedded default" or the take's file name
  bool hasDocument = false;
  bool loading = false;
  double loadProgress = 0.0;
  std::string loadStage;
  std::string rigInfo;  ///< "26,719 vertices, 57 poses, 1,596 pose sets; 100 markers, 358 frames"
  std::vector<std::string> poseNames;
  std::vector<std::string> featureNames;  ///< marker name of each feature

  CostScaleModel costScale;
  SolverView bp, independent;
  ColorBar colorBar;
  TimelineModel timeline;
  CurvesModel curves;
  InspectorModel inspector;
  MapEditorModel mapEditor;

  double lastVisibleSolveMs = -1.0;    ///< the last visible-frame re-solve after a parameter change
  double lastTakeSolveSeconds = -1.0;  ///< the last complete background re-solve of the take
  double fps = 0.0;                    ///< frames drawn per second, measured

  std::vector<std::string> recentFiles;
  std::string sessionPath;
  bool unsaved = false;
  bool exporting = false;
  double exportProgress = 0.0;
  std::string exportText;
  std::string statusLine;    ///< the latest message for the status bar
  std::string errorMessage;  ///< shown in a modal until dismissed
  bool quitPrompt = false;   ///< "save changes before quitting?"
  std::string glInfo;
};

}  // namespace blendmap::ui
