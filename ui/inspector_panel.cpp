// The Inspector panel: the vertex or marker under the mouse, its feature's pose set and weights, the marker error,
// and the chosen set beside the cheapest alternatives with their data and local costs (what switching this one
// feature would cost). The app fills InspectorModel on hover (app/studio/hover_inspector.h).

#include <imgui.h>

#include "ui/panels.h"

namespace blendmap::ui {

void inspectorPanel(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  if (ImGui::CollapsingHeader("Inspector", ImGuiTreeNodeFlags_DefaultOpen)) {
    const InspectorModel& in = m.inspector;
    if (!in.valid) {
      ImGui::TextDisabled("hover a vertex or marker; click to plot its curves");
    } else {
      ImGui::Text("%s  (%s view)", in.what.c_str(), in.solver.c_str());
      if (in.feature >= 0) {
        ImGui::Text("feature %d, marker %s", in.feature, in.marker.c_str());
        ImGui::Text("pose set: neutral + %s + %s", in.poseA.c_str(), in.poseB.c_str());
        ImGui::Text("weights: %.2f / %.2f / %.2f", in.w0, in.wa, in.wb);
        if (in.error >= 0)
          ImGui::Text("marker error %.3g", in.error);
        else
          ImGui::TextDisabled("marker missing this frame");
        if (ImGui::BeginTable("alts", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
          ImGui::TableSetupColumn("pose set", ImGuiTableColumnFlags_WidthStretch);
          ImGui::TableSetupColumn("data", ImGuiTableColumnFlags_WidthFixed, 52.0f);
          ImGui::TableSetupColumn("local", ImGuiTableColumnFlags_WidthFixed, 52.0f);
          ImGui::TableHeadersRow();
          for (const auto& a : in.alternatives) {
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            if (a.chosen)
              ImGui::TextColored(ImVec4(1, 0.85f, 0.4f, 1), "%s + %s *", a.poseA.c_str(), a.poseB.c_str());
            else
              ImGui::Text("%s + %s", a.poseA.c_str(), a.poseB.c_str());
            ImGui::TableSetColumnIndex(1);
            ImGui::Text("%.3g", a.dataCost);
            ImGui::TableSetColumnIndex(2);
            ImGui::Text("%.3g", a.localCost);
          }
          ImGui::EndTable();
        }
        ImGui::TextDisabled("data = R_i(t); local adds k_t and k_s terms (* chosen)");
      }
    }
  }
}

}  // namespace blendmap::ui
