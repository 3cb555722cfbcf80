#include "ui/studio_ui.h"

#include <imgui.h>

#include "ui/input.h"
#include "ui/panels.h"

namespace blendmap::ui {

namespace {
/// The left column's sections, then what is open and the OpenGL in use.
void leftColumn(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  parametersPanel(ui);
  viewPanel(ui);
  mapPanel(ui);
  inspectorPanel(ui);
  if (!m.glInfo.empty()) {
    ImGui::Separator();
    ImGui::TextWrapped("%s", m.rigInfo.c_str());
    ImGui::TextDisabled("%s", m.glInfo.c_str());
  }
}
}  // namespace

std::vector<render::ViewRect> drawStudioUi(StudioUi& ui, int width, int height, const LayoutOptions& options) {
  const StudioModel& m = *ui.model;
  menuBar(ui);
  // The metrics strips take the height their wrapped text needs at the viewports' widths.
  LayoutOptions withStrip = options;
  withStrip.metricsStrip =
      metricsStripHeight(ui, computeLayout(width, height, ImGui::GetFrameHeight(), ui.numViews, options).views);
  const StudioLayout l = computeLayout(width, height, ImGui::GetFrameHeight(), ui.numViews, withStrip);
  ui.metricsRects = withStrip.metricsStrip > 0 ? l.strips : std::vector<render::ViewRect>{};
  const ImGuiWindowFlags panel = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;

  ImGui::SetNextWindowPos(ImVec2(0, l.top));
  ImGui::SetNextWindowSize(ImVec2(l.left, l.middleHeight));
  if (ImGui::Begin("Studio", nullptr, panel | ImGuiWindowFlags_NoTitleBar)) leftColumn(ui);
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(width - l.right, l.top));
  ImGui::SetNextWindowSize(ImVec2(l.right, l.middleHeight));
  // The right panel follows the colouring: its title names what it explains ("###" keeps the window's identity).
  if (ImGui::Begin((legendPanelTitle(ui.view->coloring.kind) + "###colouring").c_str(), nullptr, panel))
    legendPanel(ui, l.right);
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(0, l.top + l.middleHeight));
  ImGui::SetNextWindowSize(ImVec2(l.timelineWidth, l.bottom));
  if (ImGui::Begin("Timeline", nullptr, panel)) timelinePanel(ui);
  ImGui::End();
  ImGui::SetNextWindowPos(ImVec2(l.timelineWidth, l.top + l.middleHeight));
  ImGui::SetNextWindowSize(ImVec2(width - l.timelineWidth, l.bottom));
  if (ImGui::Begin("Curves", nullptr, panel)) curvesPanel(ui);
  ImGui::End();

  // Viewports fill the middle; the window draws them after the panels.
  viewportOverlays(ui, l);
  mapLabels(m, l.views);
  dispatchBrowser(ui);
  modals(ui);
  if (ui.interactive) {
    handleKeys(ui);
    handleViewportMouse(ui, l.views);
  }
  return l.views;
}

}  // namespace blendmap::ui
