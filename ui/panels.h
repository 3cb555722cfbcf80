#pragma once
// The panels drawStudioUi (studio_ui.h) places, one .cpp each. Every panel reads the StudioModel, edits the plain
// state it is given in place (ViewState, PlaybackState, the parameters being edited) and calls ui::Actions when a
// widget reports a change; none computes anything itself.
//   menu_bar.cpp           File, View, Edit and Help; the document's name and save state on the right
//   parameters_panel.cpp   solver, k_s, k_t, sweeps, damping, and how long the last re-solves took
//   view_panel.cpp         view mode, colouring, layers, camera presets
//   map_panel.cpp          the Marker map mode's panel, and the marker names over the viewports
//   inspector_panel.cpp    the hovered feature: its pose set, weights and the cheapest alternatives
//   legend_panel.cpp       the key of the colouring: pose sets in view per solver, the colour bar, the flips key
//   timeline_panel.cpp     transport, the solve-state strip, the progress bar, energy / flips / error plots
//   curves_panel.cpp       weight curves of the selected pose or the clicked feature
//   viewport_overlays.cpp  metrics over each viewport, the status line, the loading box
//   dialogs.cpp            the message and quit modals, the help window, what the file browser's choice is for
// Shared widgets are in widgets.h, the keyboard and mouse in input.h, the window's layout in layout.h.

#include <vector>

#include "render/renderer.h"
#include "ui/layout.h"
#include "ui/studio_model.h"
#include "ui/studio_ui.h"

namespace blendmap::ui {

void menuBar(StudioUi& ui);
// The left column, top to bottom (collapsing sections of one window).
void parametersPanel(StudioUi& ui);
void viewPanel(StudioUi& ui);
/// The Marker map panel: the mode, the selected marker, the list, undo and save.
void mapPanel(StudioUi& ui);
void inspectorPanel(StudioUi& ui);
/// The legend's window content, `width` pixels wide.
void legendPanel(StudioUi& ui, float width);
/// Height of the metrics strips above viewports of these widths: the metrics wrapped to fit (0 when hidden).
float metricsStripHeight(const StudioUi& ui, const std::vector<render::ViewRect>& views);
/// The right panel's title for a colouring ("Pose sets", "Error", ...).
std::string legendPanelTitle(ColoringKind kind);
void timelinePanel(StudioUi& ui);
void curvesPanel(StudioUi& ui);
void viewportOverlays(StudioUi& ui, const StudioLayout& layout);
/// Marker names over the viewports (map mode), on the background draw list so panels stay on top.
void mapLabels(const StudioModel& m, const std::vector<render::ViewRect>& rects);
void modals(StudioUi& ui);
/// Hands a path chosen in the file browser to the app, as its purpose says.
void dispatchBrowser(StudioUi& ui);

}  // namespace blendmap::ui
