// The Timeline panel: the transport (first, step, play, step, last, loop, next pop, the frame slider, the take's
// frame number and time), the solve-state strip, the background solve's progress and the plots of energy, label
// flips and marker RMS per frame. Clicking or dragging any of them scrubs.

#include <imgui.h>

#include <algorithm>
#include <string>
#include <vector>

#include "ui/panels.h"
#include "ui/widgets.h"

namespace blendmap::ui {

void timelinePanel(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  const TimelineModel& tl = m.timeline;
  PlaybackState& pb = *ui.playback;
  Actions& a = *ui.actions;
  const int n = std::max(1, tl.numFrames);
  if (ImGui::Button("|<")) a.setFrame(0);
  ImGui::SameLine();
  if (ImGui::ArrowButton("##back", ImGuiDir_Left)) a.step(-1);
  ImGui::SameLine();
  if (ImGui::Button(pb.playing ? "Pause" : "Play ", ImVec2(52, 0))) a.togglePlay();
  ImGui::SameLine();
  if (ImGui::ArrowButton("##fwd", ImGuiDir_Right)) a.step(1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) a.setFrame(n - 1);
  ImGui::SameLine();
  ImGui::Checkbox("loop", &pb.loop);
  ImGui::SameLine();
  if (ImGui::Button("next pop")) a.jumpToNextPop();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("jump to the next frame where many features change pose set (N)");
  ImGui::SameLine();
  const int fileFrame = pb.frame < static_cast<int>(tl.frameNumbers.size()) ? tl.frameNumbers[pb.frame] : pb.frame;
  ImGui::Text("#%d  %.2f s / %.2f s", fileFrame, pb.frame / std::max(1.0, tl.fps), n / std::max(1.0, tl.fps));

  // The slider, the strip and the plots share one frame ruler over the full width, so the slider's grab, the
  // strip's playhead and the plots' line are at the same x.
  int frame = pb.frame;
  if (frameSlider("##frame", tl.numFrames, frame, ImGui::GetFrameHeight())) a.setFrame(frame);
  int scrub = pb.frame;
  if (timelineStrip(tl, pb.frame, 16.0f, scrub) && scrub != pb.frame) a.setFrame(scrub);
  std::string progress = tl.progressText;
  if (tl.solving && tl.etaSeconds >= 0) progress += ", about " + duration(tl.etaSeconds) + " left";
  // The bar takes the strip's colours: amber while frames are being solved, green once all are.
  ImGui::PushStyleColor(ImGuiCol_PlotHistogram, tl.solving ? IM_COL32(235, 175, 40, 255) : IM_COL32(60, 170, 90, 255));
  ImGui::PushStyleColor(ImGuiCol_Text, tl.solving ? IM_COL32(20, 20, 20, 255) : IM_COL32(240, 240, 240, 255));
  ImGui::ProgressBar(tl.solving ? static_cast<float>(tl.progress) : 1.0f, ImVec2(-1, 0), progress.c_str());
  ImGui::PopStyleColor(2);
  const float plotH = std::max(24.0f, (ImGui::GetContentRegionAvail().y - 8) / 3.0f);
  const std::vector<Rgb> energyColor{{0.55f, 0.75f, 1.0f}}, flipColor{{1.0f, 0.55f, 0.25f}},
      errColor{{0.9f, 0.35f, 0.5f}};
  if (plotFrames("##energy", {&tl.energy}, energyColor, tl.numFrames, pb.frame, plotH, "energy", scrub))
    a.setFrame(scrub);
  // In the compare view the baseline's flips are overlaid (dashed grey), so the difference shows at a glance.
  const bool overlay = tl.overlayFlips.size() == tl.flips.size() && !tl.flips.empty();
  PlotStyle flipStyle;
  std::vector<const std::vector<float>*> flipSeries{&tl.flips};
  std::vector<Rgb> flipColors = flipColor;
  if (overlay) {
    flipSeries.insert(flipSeries.begin(), &tl.overlayFlips);  // under BP's line
    flipColors.insert(flipColors.begin(), Rgb{0.62f, 0.64f, 0.70f});
    flipStyle.dashed = {1, 0};
  }
  if (plotFrames("##flips", flipSeries, flipColors, tl.numFrames, pb.frame, plotH,
                 overlay ? "flips (pose-set changes): BP, baseline dashed" : "flips (pose-set changes)", scrub,
                 flipStyle))
    a.setFrame(scrub);
  PlotStyle last;
  last.ruler = true;
  if (plotFrames("##error", {&tl.error}, errColor, tl.numFrames, pb.frame, plotH, "marker RMS", scrub, last))
    a.setFrame(scrub);
}

}  // namespace blendmap::ui
