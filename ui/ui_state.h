#pragma once
// The plain state the studio's panels edit. No ImGui here: the app's logic, sessions and tests use these structs
// without a window, and the panels (panels.h) edit them in place and then tell the app through ui::Actions.

#include <string>

#include "core/util/enum_names.h"

namespace blendmap::ui {

/// Which solution the viewport shows: BP, the independent baseline, or both side by side with one camera.
enum class ViewMode { Bp, Independent, Compare };

/// The names of ViewMode (--view, sessions, screenshots' JSON); "baseline" is still read.
inline constexpr core::EnumNames<ViewMode, 4> kViewModeNames{
    "view mode",
    {{
        {ViewMode::Bp, "bp"},
        {ViewMode::Independent, "independent"},
        {ViewMode::Compare, "compare"},
        {ViewMode::Independent, "baseline", core::EnumAlias::Yes},
    }}};

/// How the face is coloured.
enum class ColoringKind {
  PoseSet,  ///< each distinct pose set its own stable colour (the paper's Figure 1 b/d), with a legend
  Weight,   ///< W_p(v) of one pose as a heat map with a colour bar
  Error,    ///< fit error: distance to the truth mesh where one is loaded, else the owning marker's error
  Flips,    ///< where the owning feature's pose set changed since the previous frame
  Plain,    ///< skin grey, for looking at the shape
};

/// The names of ColoringKind; Weight is written "weight:<pose>" (coloringName).
inline constexpr core::EnumNames<ColoringKind, 5> kColoringKindNames{"colouring",
                                                                     {{
                                                                         {ColoringKind::PoseSet, "poseset"},
                                                                         {ColoringKind::Weight, "weight"},
                                                                         {ColoringKind::Error, "error"},
                                                                         {ColoringKind::Flips, "flips"},
                                                                         {ColoringKind::Plain, "plain"},
                                                                     }}};

struct Coloring {
  ColoringKind kind = ColoringKind::PoseSet;
  std::string pose;  ///< the pose shown by ColoringKind::Weight (a rig pose name)
  bool operator==(const Coloring& o) const { return kind == o.kind && pose == o.pose; }
};

/// Layers of a viewport, each toggled on its own.
struct LayerToggles {
  bool mesh = true;           ///< the blended face
  bool wireframe = false;     ///< its polygon edges
  bool lit = true;            ///< shading with normals (off: flat colours, as pixel tests want)
  bool targets = true;        ///< aligned target markers (white discs)
  bool reconstructed = true;  ///< the blended mesh at the marker vertices (small blue discs)
  bool errors = true;         ///< vectors from reconstructed to target markers, coloured by error
};

/// The "Marker map" mode: correcting which rig vertex a marker sits on (issue #4). Pick a marker (click it in the
/// viewport or choose it from the panel's list), then click the face where it belongs.
struct MapEditState {
  bool active = false;         ///< the mode is on: viewport clicks pick markers and vertices instead of features
  int marker = -1;             ///< selected take marker (-1: none)
  bool pickingVertex = false;  ///< the next click on the face re-maps the selected marker
  bool showNames = true;       ///< draw every marker's name beside it
  std::string filter;          ///< the panel list shows markers whose name contains this
};

struct ViewState {
  ViewMode mode = ViewMode::Bp;
  Coloring coloring;
  LayerToggles layers;
  /// Errors at or above this many rig units show in the hottest colour (error colouring and error vectors);
  /// 0 = automatic (2% of the face's radius, set when a document opens).
  double errorScale = 0.0;
  int selectedFeature = -1;      ///< feature whose curves the Curves panel shows (-1: none)
  int selectedPose = -1;         ///< pose whose mean weight curve the Curves panel shows (-1: none)
  bool curvesUnitRange = false;  ///< the Curves panel's y axis 0..1 (false: fitted to the curves)
  bool showHelp = false;
  bool showMetrics = true;
  MapEditState mapEdit;  ///< not saved in sessions (the edits themselves are)
};

/// The timeline's transport.
struct PlaybackState {
  int frame = 0;  ///< current frame index (0-based, into the take's frames)
  bool playing = false;
  bool loop = true;
  double speed = 1.0;  ///< multiple of the take's frame rate
};

std::string viewModeName(ViewMode m);  ///< "bp", "independent", "compare"
/// Parses the names of kViewModeNames; false (with `error` naming the accepted ones) for anything else.
bool parseViewMode(const std::string& s, ViewMode& out, std::string* error = nullptr);
std::string coloringName(const Coloring& c);  ///< "poseset", "weight:<pose>", "error", "flips", "plain"
/// Parses the names coloringName writes; false (with `error` filled) for anything else.
bool parseColoring(const std::string& s, Coloring& out, std::string* error = nullptr);

}  // namespace blendmap::ui
