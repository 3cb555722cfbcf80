// The Curves panel: weight curves over the take of the selected pose (the primary solve and the baseline), of the
// clicked feature's poses, or of the six largest poses, with the take's truth curves dashed when it has them; the
// pose chooser and the y range (fitted or 0..1); y ticks and the frame ruler; click or drag to scrub.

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
  ImGui::SameLine();
  ImGui::Checkbox("0..1", &v.curvesUnitRange);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("y axis from 0 to 1 (off: fitted to the curves)");
  if (c.hasTruth) {
    ImGui::SameLine();
    ImGui::TextDisabled("dashed: the take's truth");
  }
  bool first = true;
  for (size_t k = 0; k < c.names.size(); ++k) {
    if (k < c.truth.size() && c.truth[k]) continue;  // the key names each pose once; its truth is the dashed twin
    if (!first) ImGui::SameLine();
    first = false;
    ImGui::TextColored(rgbVec(c.colors[k % c.colors.size()]), "%s", c.names[k].c_str());
  }
  std::vector<const std::vector<float>*> series;
  for (const auto& s : c.series) series.push_back(&s);
  int scrub = ui.playback->frame;
  const float h = std::max(30.0f, ImGui::GetContentRegionAvail().y - 4);
  PlotStyle style;
  style.fixedUnit = v.curvesUnitRange;
  style.ruler = true;
  style.dashed = c.truth;
  if (!series.empty() &&
      plotFrames("##curves", series, c.colors, m.timeline.numFrames, ui.playback->frame, h, "weight", scrub, style))
    ui.actions->setFrame(scrub);
}

}  // namespace blendmap::ui
