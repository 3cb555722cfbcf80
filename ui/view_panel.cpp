// The View panel: BP, baseline or both side by side; the colouring (and its pose or error scale); the layers;
// camera presets. It edits ViewState in place and tells the app through Actions::viewChanged.

#include <imgui.h>

#include "ui/panels.h"

namespace blendmap::ui {

void viewPanel(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    ViewState& v = *ui.view;
    bool changed = false;
    int mode = static_cast<int>(v.mode);
    changed |= ImGui::RadioButton("BP", &mode, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("baseline", &mode, 1);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("compare", &mode, 2);
    v.mode = static_cast<ViewMode>(mode);
    int kind = static_cast<int>(v.coloring.kind);
    const char* kinds[] = {"pose sets", "weight of a pose", "fit error", "label changes", "plain"};
    ImGui::SetNextItemWidth(-60);
    if (ImGui::Combo("colour", &kind, kinds, 5)) {
      v.coloring.kind = static_cast<ColoringKind>(kind);
      if (v.coloring.kind == ColoringKind::Weight && v.coloring.pose.empty() && !m.poseNames.empty())
        v.coloring.pose = m.poseNames.front();
      changed = true;
    }
    if (v.coloring.kind == ColoringKind::Weight) {
      ImGui::SetNextItemWidth(-60);
      if (ImGui::BeginCombo("pose", v.coloring.pose.c_str())) {
        for (size_t k = 0; k < m.poseNames.size(); ++k)
          if (ImGui::Selectable(m.poseNames[k].c_str(), m.poseNames[k] == v.coloring.pose)) {
            v.coloring.pose = m.poseNames[k];
            v.selectedPose = static_cast<int>(k);
            changed = true;
          }
        ImGui::EndCombo();
      }
    }
    if (v.coloring.kind == ColoringKind::Error || v.layers.errors) {
      float scale = static_cast<float>(v.errorScale);
      ImGui::SetNextItemWidth(-60);
      if (ImGui::SliderFloat("err. scale", &scale, 1e-3f, 10.0f, "%.3g", ImGuiSliderFlags_Logarithmic)) {
        v.errorScale = scale;
        changed = true;
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("errors of this size (rig units) show in the hottest colour");
    }
    changed |= ImGui::Checkbox("face", &v.layers.mesh);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("wire", &v.layers.wireframe);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("shading", &v.layers.lit);
    changed |= ImGui::Checkbox("targets", &v.layers.targets);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("fit", &v.layers.reconstructed);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("errors", &v.layers.errors);
    if (ImGui::Button("Front")) ui.actions->cameraPreset(false);
    ImGui::SameLine();
    if (ImGui::Button("Side")) ui.actions->cameraPreset(true);
    ImGui::SameLine();
    if (ImGui::Button("Frame face")) ui.actions->frameFace();
    if (changed) ui.actions->viewChanged();
  }
}

}  // namespace blendmap::ui
