// The Curves panel: weight curves over the take of the selected pose (BP and baseline), of the clicked feature's
// poses, or of the six largest poses; the pose chooser; click or drag to scrub.

#include <imgui.h>

#include <algorithm>
#include <vector>

#include "ui/panels.h"
#include "ui/widgets.h"

namespace blendmap::ui {

void curvesPanel(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  const CurvesModel& c = m.curves;
  ViewState& v = *ui.view;
  ImGui::TextUnformatted(c.title.c_str());
  const char* current = v.selectedPose >= 0 && v.selectedPose < static_cast<int>(m.poseNames.size())
                            ? m.poseNames[v.selectedPose].c_str()
                            : "largest poses";
  ImGui::SetNextItemWidth(160);
  if (ImGui::BeginCombo("##pose", current)) {
    if (ImGui::Selectable("largest poses", v.selectedPose < 0))
      v.selectedPose = -1, v.selectedFeature = -1, ui.actions->viewChanged();
    for (size_t k = 0; k < m.poseNames.size(); ++k)
      if (ImGui::Selectable(m.poseNames[k].c_str(), v.selectedPose == static_cast<int>(k))) {
        v.selectedPose = static_cast<int>(k);
        v.selectedFeature = -1;
        ui.actions->viewChanged();
      }
    ImGui::EndCombo();
  }
  if (v.selectedFeature >= 0) {
    ImGui::SameLine();
    if (ImGui::Button("clear feature")) v.selectedFeature = -1, ui.actions->viewChanged();
  }
  for (size_t k = 0; k < c.names.size(); ++k) {
    if (k) ImGui::SameLine();
    ImGui::TextColored(rgbVec(c.colors[k % c.colors.size()]), "%s", c.names[k].c_str());
  }
  std::vector<const std::vector<float>*> series;
  for (const auto& s : c.series) series.push_back(&s);
  int scrub = ui.playback->frame;
  const float h = std::max(30.0f, ImGui::GetContentRegionAvail().y - 4);
  if (!series.empty() &&
      plotFrames("##curves", series, c.colors, m.timeline.numFrames, ui.playback->frame, h, "weight 0..1", scrub, true))
    ui.actions->setFrame(scrub);
}

}  // namespace blendmap::ui
