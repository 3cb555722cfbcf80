#pragma once
// Per-vertex colours of the face for each colouring (ui::ColoringKind), the pose-set legend and the colour bar.
//
// Every vertex is owned by the feature with the largest blending weight there (Document::owner); categorical
// colourings (pose sets, label changes) colour a vertex by its owner, and only on the face (the rig's moving
// vertices), the rest of the head staying skin grey. The legend lists the sets in view: coverage is the share of the
// visible face's area (Document::vertexArea over the face vertices a viewport shows, visibility.h) whose owner uses
// the set; without a visibility mask, of the whole face.

#include <Eigen/Core>
#include <vector>

#include "app/palette/palette.h"
#include "app/studio/document.h"
#include "app/studio/solve_scheduler.h"
#include "render/mesh_data.h"
#include "ui/studio_model.h"
#include "ui/ui_state.h"

namespace blendmap::studio {

/// A palette colour as a row of a colour matrix (render::Points3f).
inline Eigen::RowVector3f colorRow(const palette::Color& c) {
  return {c[0], c[1], c[2]};
}

struct ColoringInputs {
  const Document* doc = nullptr;
  const core::FrameSolution* solution = nullptr;
  const core::FrameSolution* previous = nullptr;  ///< the previous frame (label changes), may be null
  const FrameStats* stats = nullptr;              ///< feature errors, may be null
  const render::Points3f* mesh = nullptr;         ///< the blended mesh (#V by 3), for errors against the truth
  int frame = 0;
  double errorScale = 0.1;  ///< rig units shown in the hottest colour
};

struct ColoringResult {
  render::Points3f colors;  ///< #V by 3
  bool categorical = false;
  ui::ColorBar bar;
  ui::ColorKey key;  ///< the flips colouring's key, with the features in each colour
};

/// The palette key of a label (its two poses, palette::poseSetKey).
uint64_t labelKey(const core::LabelSet& labels, int label);

/// The keys of the pose sets a solution shows on the face (those of the features owning a face vertex), sorted and
/// unique: what the app resolves colour clashes over (palette::PoseSetColors::resolve).
std::vector<uint64_t> setsOnFace(const Document& doc, const core::FrameSolution& solution);

/// Colours the face. Pose-set colours come from `colors` (resolved over the sets on screen).
ColoringResult colorFace(const ColoringInputs& in, const ui::Coloring& coloring, const palette::PoseSetColors& colors);

/// The pose sets over the visible face (`visible`: per vertex, may be null for the whole face) with their coverage,
/// largest first; colours from `colors`. `scope` (may be null) receives what was counted over.
std::vector<ui::LegendEntry> poseSetLegend(const Document& doc, const core::FrameSolution& solution,
                                           const palette::PoseSetColors& colors,
                                           const std::vector<char>* visible = nullptr,
                                           ui::LegendScope* scope = nullptr);

}  // namespace blendmap::studio
