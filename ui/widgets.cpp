#include "ui/widgets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ui/axis.h"

namespace blendmap::ui {

ImU32 rgbU32(const Rgb& c, float alpha) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], alpha));
}
ImVec4 rgbVec(const Rgb& c) {
  return ImVec4(c[0], c[1], c[2], 1.0f);
}

std::string duration(double s) {
  if (s < 0) return "?";
  if (s < 1.0) return fmt("%.0f ms", s * 1000.0);
  if (s < 120.0) return fmt("%.1f s", s);
  return fmt("%.0f min", s / 60.0);
}

bool logParameter(const char* label, double* v, double typedMin, double typedMax, const char* help) {
  ImGui::PushID(label);
  bool changed = false;
  float f = static_cast<float>(std::max(*v, 1e-3));
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.58f);
  if (ImGui::SliderFloat("##slider", &f, 1e-3f, 100.0f, "%.4g", ImGuiSliderFlags_Logarithmic)) {
    *v = f;
    changed = true;
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.6f);
  double typed = *v;
  if (ImGui::InputDouble("##typed", &typed, 0.0, 0.0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue) &&
      typed >= typedMin && typed <= typedMax) {
    *v = typed;
    changed = true;
  }
  ImGui::SameLine();
  ImGui::TextUnformatted(label);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", help);
  ImGui::PopID();
  return changed;
}

bool plotFrames(const char* id, const std::vector<const std::vector<float>*>& series, const std::vector<Rgb>& colors,
                int numFrames, int frame, float height, const std::string& label, int& scrubTo, bool fixedUnit) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(10.0f, ImGui::GetContentRegionAvail().x);
  ImGui::InvisibleButton(id, ImVec2(w, height));
  bool scrub = false;
  if (ImGui::IsItemActive() && numFrames > 0) {
    scrubTo = std::clamp(static_cast<int>((ImGui::GetIO().MousePos.x - p.x) / w * numFrames), 0, numFrames - 1);
    scrub = true;
  }
  dl->AddRectFilled(p, ImVec2(p.x + w, p.y + height), IM_COL32(24, 26, 32, 255));
  float lo = 0.0f, hi = fixedUnit ? 1.0f : 0.0f;
  if (!fixedUnit)
    for (const auto* s : series)
      for (float v : *s)
        if (std::isfinite(v)) hi = std::max(hi, v), lo = std::min(lo, v);
  if (hi <= lo) hi = lo + 1.0f;
  if (numFrames > 1)
    for (size_t k = 0; k < series.size(); ++k) {
      const auto& s = *series[k];
      ImVec2 prev;
      bool havePrev = false;
      for (int f = 0; f < numFrames && f < static_cast<int>(s.size()); ++f) {
        if (!std::isfinite(s[f])) {
          havePrev = false;
          continue;
        }
        const ImVec2 q(p.x + w * f / (numFrames - 1), p.y + height - 2 - (height - 4) * (s[f] - lo) / (hi - lo));
        if (havePrev) dl->AddLine(prev, q, rgbU32(colors[k % colors.size()]), 1.5f);
        prev = q;
        havePrev = true;
      }
    }
  if (numFrames > 1) {
    const float x = p.x + w * frame / (numFrames - 1);
    dl->AddLine(ImVec2(x, p.y), ImVec2(x, p.y + height), IM_COL32(255, 255, 255, 200), 1.0f);
  }
  const std::string text = label + (fixedUnit ? "" : "  (max " + fmt("%.3g", hi) + ")");
  dl->AddText(ImVec2(p.x + 4, p.y + 2), IM_COL32(200, 200, 210, 255), text.c_str());
  return scrub;
}

bool timelineStrip(const TimelineModel& tl, int frame, float height, int& scrubTo) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(10.0f, ImGui::GetContentRegionAvail().x);
  ImGui::InvisibleButton("##strip", ImVec2(w, height));
  const int n = tl.numFrames;
  bool scrub = false;
  if (ImGui::IsItemActive() && n > 0) {
    scrubTo = std::clamp(static_cast<int>((ImGui::GetIO().MousePos.x - p.x) / w * n), 0, n - 1);
    scrub = true;
  }
  dl->AddRectFilled(p, ImVec2(p.x + w, p.y + height), IM_COL32(40, 42, 48, 255));
  for (int f = 0; f < n && f < static_cast<int>(tl.status.size()); ++f) {
    ImU32 c = IM_COL32(85, 88, 96, 255);
    switch (tl.status[f]) {
      case FrameStatus::Stale:
        c = IM_COL32(85, 88, 96, 255);
        break;
      case FrameStatus::Preview:
        c = IM_COL32(150, 210, 160, 255);
        break;
      case FrameStatus::InProgress:
        c = IM_COL32(235, 175, 40, 255);
        break;
      case FrameStatus::Solved:
        c = IM_COL32(60, 170, 90, 255);
        break;
    }
    const float x0 = p.x + w * f / n, x1 = p.x + w * (f + 1) / n;
    dl->AddRectFilled(ImVec2(x0, p.y + 6), ImVec2(std::max(x1, x0 + 1), p.y + height), c);
  }
  for (int f : tl.pops) {
    const float x = p.x + w * (f + 0.5f) / std::max(1, n);
    dl->AddLine(ImVec2(x, p.y), ImVec2(x, p.y + 6), IM_COL32(255, 130, 40, 255), 1.0f);
  }
  if (n > 0) {
    const float x = p.x + w * (frame + 0.5f) / n;
    dl->AddRectFilled(ImVec2(x - 1, p.y), ImVec2(x + 1, p.y + height), IM_COL32(255, 255, 255, 255));
  }
  return scrub;
}

void colorBarWidget(const ColorBar& bar, float width) {
  if (!bar.visible || bar.colors.empty()) return;
  ImGui::TextUnformatted(bar.title.c_str());
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float h = 14.0f;
  const int n = static_cast<int>(bar.colors.size());
  for (int k = 0; k + 1 < n; ++k) {
    const float x0 = p.x + width * k / (n - 1), x1 = p.x + width * (k + 1) / (n - 1);
    dl->AddRectFilledMultiColor(ImVec2(x0, p.y), ImVec2(x1, p.y + h), rgbU32(bar.colors[k]), rgbU32(bar.colors[k + 1]),
                                rgbU32(bar.colors[k + 1]), rgbU32(bar.colors[k]));
  }
  // A scale under the bar: nice tick values with marks and labels (the last one "+" for errors, which clamp).
  const float labelY = p.y + h + 5;
  const std::vector<double> ticks = niceTicks(bar.min, bar.max, std::max(2, static_cast<int>(width / 60)));
  const double step = niceStep(bar.min, bar.max, std::max(2, static_cast<int>(width / 60)));
  const bool clamps = bar.max > bar.min && bar.title.find("error") != std::string::npos;
  const ImU32 ink = ImGui::GetColorU32(ImGuiCol_Text);
  for (size_t k = 0; k < ticks.size(); ++k) {
    const float x = p.x + width * static_cast<float>((ticks[k] - bar.min) / (bar.max - bar.min));
    dl->AddLine(ImVec2(x, p.y + h), ImVec2(x, p.y + h + 4), ink, 1.0f);
    const std::string label = tickLabel(ticks[k], step);
    const float tw = ImGui::CalcTextSize(label.c_str()).x;
    dl->AddText(ImVec2(std::clamp(x - tw * 0.5f, p.x, p.x + width - tw), labelY), ink, label.c_str());
  }
  ImGui::Dummy(ImVec2(width, h + 5 + ImGui::GetTextLineHeight()));
  if (clamps) ImGui::TextDisabled("%s and more show in the end colour", tickLabel(bar.max, step / 10).c_str());
}

}  // namespace blendmap::ui
