// The panel on the right explains the colouring in force: for pose sets the legend of each solver shown (both in the
// compare view), the sets in view with their colour and share of the visible face; for weights and errors the colour
// bar; for flips the key of each solver shown with its counts; for the plain colouring a line saying so. A pose-set
// legend beside an error colouring would name colours that are not on the face.

#include <imgui.h>

#include <string>

#include "ui/panels.h"
#include "ui/widgets.h"

namespace blendmap::ui {

namespace {

void legendTable(const SolverView& sv, float height) {
  const int n = static_cast<int>(sv.legend.size());
  const LegendScope& scope = sv.legendScope;
  if (scope.inView) {
    ImGui::Text("%s: %d pose set%s in view", sv.name.c_str(), n, n == 1 ? "" : "s");
    ImGui::TextDisabled("%d on the face; %.0f%% of the face in view", scope.setsOnFace, 100.0 * scope.visibleShare);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "The legend counts the face vertices this viewport shows (in the frustum, facing the camera,\n"
          "not hidden): \"view\" is each set's share of the visible face's area.");
  } else {
    ImGui::Text("%s: %d pose set%s on the face", sv.name.c_str(), n, n == 1 ? "" : "s");
  }
  if (ImGui::BeginTable(("legend" + sv.name).c_str(), 3,
                        ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV,
                        ImVec2(0, height))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 18.0f);
    ImGui::TableSetupColumn("neutral + poses", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn(sv.legendScope.inView ? "view" : "face", ImGuiTableColumnFlags_WidthFixed, 44.0f);
    ImGui::TableHeadersRow();
    for (size_t k = 0; k < sv.legend.size(); ++k) {
      const LegendEntry& e = sv.legend[k];
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::PushID(static_cast<int>(k));
      ImGui::ColorButton("##c", rgbVec(e.color), ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoBorder,
                         ImVec2(14, 14));
      ImGui::PopID();
      ImGui::TableSetColumnIndex(1);
      ImGui::Text("%s + %s", e.poseA.c_str(), e.poseB.c_str());
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s + %s\n%d feature%s, %.1f%% of the %s", e.poseA.c_str(), e.poseB.c_str(), e.features,
                          e.features == 1 ? "" : "s", 100.0 * e.coverage,
                          sv.legendScope.inView ? "visible face" : "face");
      ImGui::TableSetColumnIndex(2);
      ImGui::Text("%4.1f%%", 100.0 * e.coverage);
    }
    ImGui::EndTable();
  }
}

void colorKeyTable(const SolverView& sv) {
  const ColorKey& key = sv.key;
  ImGui::TextWrapped("%s: %s", sv.name.c_str(), key.visible ? key.title.c_str() : "nothing solved yet");
  for (size_t k = 0; k < key.rows.size(); ++k) {
    const ColorKey::Row& r = key.rows[k];
    ImGui::PushID(static_cast<int>(k));
    ImGui::ColorButton("##k", rgbVec(r.color), ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoBorder,
                       ImVec2(14, 14));
    ImGui::PopID();
    ImGui::SameLine();
    if (r.features >= 0)
      ImGui::Text("%s: %d feature%s", r.text.c_str(), r.features, r.features == 1 ? "" : "s");
    else
      ImGui::TextUnformatted(r.text.c_str());
  }
  ImGui::Spacing();
}

}  // namespace

std::string legendPanelTitle(ColoringKind kind) {
  switch (kind) {
    case ColoringKind::PoseSet:
      return "Pose sets";
    case ColoringKind::Weight:
      return "Pose weight";
    case ColoringKind::Error:
      return "Error";
    case ColoringKind::Flips:
      return "Flips";
    case ColoringKind::Plain:
      break;
  }
  return "Colouring";
}

void legendPanel(StudioUi& ui, float width) {
  const StudioModel& m = *ui.model;
  const ColoringKind kind = ui.view->coloring.kind;
  const bool showBp = ui.view->mode != ViewMode::Independent, showBase = ui.view->mode != ViewMode::Bp;
  switch (kind) {
    case ColoringKind::PoseSet: {
      const bool two = ui.view->mode == ViewMode::Compare;
      const float avail = ImGui::GetContentRegionAvail().y;
      const float header = 2.0f * ImGui::GetTextLineHeightWithSpacing();
      const float h = two ? avail * 0.5f - header - 6 : avail - header - 4;
      if (showBp) legendTable(m.bp, h);
      if (showBase) legendTable(m.independent, h);
      break;
    }
    case ColoringKind::Weight:
    case ColoringKind::Error:
      colorBarWidget(m.colorBar, width - 24);
      if (!m.colorBar.visible) ImGui::TextDisabled("nothing solved yet");
      if (kind == ColoringKind::Error) {
        ImGui::Spacing();
        ImGui::TextWrapped("The scale is View's \"err. scale\"; grey skin has no error measured.");
      }
      break;
    case ColoringKind::Flips:
      if (showBp) colorKeyTable(m.bp);
      if (showBase) colorKeyTable(m.independent);
      break;
    case ColoringKind::Plain:
      ImGui::TextWrapped("Plain colouring: the face in skin grey, nothing to key. P shows the pose sets.");
      break;
  }
}

}  // namespace blendmap::ui
