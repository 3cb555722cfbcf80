// The Marker map mode (issue #4): the panel with the selected marker, Re-pick, Undo, Save map and the filterable
// marker list with each marker's vertex and error; and the markers' names drawn over the viewports while the mode
// is on. Clicks in the viewport are input.cpp's (they call Actions::mapClick).

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "ui/panels.h"

namespace blendmap::ui {

void mapPanel(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  const MapEditorModel& mm = m.mapEditor;
  MapEditState& me = ui.view->mapEdit;
  FileBrowserState& b = *ui.browser;
  ImGui::SetNextItemOpen(me.active, ImGuiCond_Always);
  const std::string header = std::string("Marker map") +
                             (mm.edited ? " (" + std::to_string(mm.edited) + " moved)" : "") +
                             (mm.unsaved ? " *" : "") + "###mapheader";
  const bool open = ImGui::CollapsingHeader(header.c_str());
  if (open != me.active) {
    me.active = open;
    if (!open) me.pickingVertex = false;
    ui.actions->viewChanged();
  }
  if (!open || !m.hasDocument) return;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.85f, 0.4f, 1));
  ImGui::TextWrapped("%s", mm.hint.c_str());
  ImGui::PopStyleColor();
  if (mm.rebuilding) {
    ImGui::ProgressBar(static_cast<float>(mm.rebuildProgress), ImVec2(-1, 0),
                       ("rebuilding: " + mm.rebuildStage).c_str());
  }
  const int nm = static_cast<int>(mm.markers.size());
  if (me.marker >= 0 && me.marker < nm) {
    const int k = me.marker;
    ImGui::Text("%s: vertex %d", mm.markers[k].c_str(), mm.vertices[k]);
    if (mm.vertices[k] != mm.fileVertices[k]) {
      ImGui::SameLine();
      ImGui::TextDisabled("(file: %d)", mm.fileVertices[k]);
    }
    if (k < static_cast<int>(mm.error.size()) && std::isfinite(mm.error[k]))
      ImGui::Text("target to vertex on this frame: %.3f", mm.error[k]);
    if (k < static_cast<int>(mm.heldOut.size()) && mm.heldOut[k]) ImGui::TextDisabled("held out (not a feature)");
    if (ImGui::Button(me.pickingVertex ? "Picking... (Esc)" : "Re-pick vertex")) me.pickingVertex = !me.pickingVertex;
    ImGui::SameLine();
    if (ImGui::Button("Deselect")) ui.actions->selectMapMarker(-1);
  }
  ImGui::BeginDisabled(!mm.canUndo);
  if (ImGui::Button("Undo")) ui.actions->undoMapEdit();
  ImGui::EndDisabled();
  if (mm.canUndo && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Ctrl+Z: undo %s", mm.undoText.c_str());
  ImGui::SameLine();
  ImGui::BeginDisabled(mm.rebuilding);
  if (ImGui::Button("Save map...")) openBrowser(b, BrowsePurpose::SaveMap, mm.mapPath);
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Checkbox("names", &me.showNames)) ui.actions->viewChanged();
  ImGui::TextDisabled("%s%s",
                      mm.mapPath.empty() ? "map: the take's own"
                                         : ("map: " + std::filesystem::path(mm.mapPath).filename().string()).c_str(),
                      mm.unsaved ? ", unsaved edits" : "");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##mapfilter", "filter markers", &me.filter);
  const float listH = std::min(220.0f, ImGui::GetTextLineHeightWithSpacing() * (nm + 1.5f));
  if (ImGui::BeginTable("maplist", 3, ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV,
                        ImVec2(0, listH))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("marker", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("vertex", ImGuiTableColumnFlags_WidthFixed, 62.0f);
    ImGui::TableSetupColumn("error", ImGuiTableColumnFlags_WidthFixed, 52.0f);
    ImGui::TableHeadersRow();
    for (int k = 0; k < nm; ++k) {
      if (!me.filter.empty() && mm.markers[k].find(me.filter) == std::string::npos) continue;
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      const bool moved = mm.vertices[k] != mm.fileVertices[k];
      const std::string label = mm.markers[k] + (moved ? " *" : "") + "##m" + std::to_string(k);
      if (ImGui::Selectable(label.c_str(), me.marker == k, ImGuiSelectableFlags_SpanAllColumns))
        ui.actions->selectMapMarker(k);
      ImGui::TableSetColumnIndex(1);
      ImGui::Text("%d", mm.vertices[k]);
      ImGui::TableSetColumnIndex(2);
      if (k < static_cast<int>(mm.error.size()) && std::isfinite(mm.error[k]))
        ImGui::Text("%.3f", mm.error[k]);
      else
        ImGui::TextDisabled("-");
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("* moved; error: target to its vertex, rig units");
}

void mapLabels(const StudioModel& m, const std::vector<render::ViewRect>& rects) {
  if (m.mapEditor.labels.empty()) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  for (const ScreenLabel& l : m.mapEditor.labels) {
    if (l.view < 0 || l.view >= static_cast<int>(rects.size())) continue;
    const render::ViewRect& r = rects[l.view];
    const ImVec2 p(r.x + l.x + 7.0f, r.y + l.y - 7.0f);
    const ImVec2 size = ImGui::CalcTextSize(l.text.c_str());
    dl->PushClipRect(ImVec2(r.x, r.y), ImVec2(r.x + r.width, r.y + r.height), true);
    dl->AddRectFilled(ImVec2(p.x - 2, p.y - 1), ImVec2(p.x + size.x + 2, p.y + size.y + 1),
                      l.highlight ? IM_COL32(90, 70, 0, 220) : IM_COL32(0, 0, 0, 150), 2.0f);
    dl->AddText(p, l.highlight ? IM_COL32(255, 220, 40, 255) : IM_COL32(235, 235, 235, 255), l.text.c_str());
    dl->PopClipRect();
  }
}

}  // namespace blendmap::ui
