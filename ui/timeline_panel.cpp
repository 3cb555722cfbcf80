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
  int frame = pb.frame;
  ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 190));
  if (ImGui::SliderInt("##frame", &frame, 0, n - 1, "frame %d")) a.setFrame(frame);
  ImGui::SameLine();
  const int fileFrame = pb.frame < static_cast<int>(tl.frameNumbers.size()) ? tl.frameNumbers[pb.frame] : pb.frame;
  ImGui::Text("#%d  %.2f s / %.2f s", fileFrame, pb.frame / std::max(1.0, tl.fps), n / std::max(1.0, tl.fps));

  int scrub = pb.frame;
  if (timelineStrip(tl, pb.frame, 16.0f, scrub) && scrub != pb.frame) a.setFrame(scrub);
  std::string progress = tl.progressText;
  if (tl.solving && tl.etaSeconds >= 0) progress += ", about " + duration(tl.etaSeconds) + " left";
  ImGui::ProgressBar(tl.solving ? static_cast<float>(tl.progress) : 1.0f, ImVec2(-1, 0), progress.c_str());
  const float plotH = std::max(24.0f, (ImGui::GetContentRegionAvail().y - 8) / 3.0f);
  const std::vector<Rgb> energyColor{{0.55f, 0.75f, 1.0f}}, flipColor{{1.0f, 0.55f, 0.25f}},
      errColor{{0.9f, 0.35f, 0.5f}};
  if (plotFrames("##energy", {&tl.energy}, energyColor, tl.numFrames, pb.frame, plotH, "energy", scrub))
    a.setFrame(scrub);
  if (plotFrames("##flips", {&tl.flips}, flipColor, tl.numFrames, pb.frame, plotH, "flips (pose-set changes)", scrub))
    a.setFrame(scrub);
  if (plotFrames("##error", {&tl.error}, errColor, tl.numFrames, pb.frame, plotH, "marker RMS", scrub))
    a.setFrame(scrub);
}

}  // namespace blendmap::ui
