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

namespace {
// A full-width strip over the frames (a plot or the slider): its place, the frame axis both share so their
// playheads line up, and the frame the mouse drags it to (-1 when not dragged).
struct FrameStrip {
  ImVec2 origin;
  float width;
  FrameAxis axis;
  int dragTo = -1;
};
FrameStrip frameStrip(const char* id, int numFrames, float height) {
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(10.0f, ImGui::GetContentRegionAvail().x);
  FrameStrip strip{p, w, FrameAxis{p.x, w, numFrames}};
  ImGui::InvisibleButton(id, ImVec2(w, height));
  if (ImGui::IsItemActive() && numFrames > 0) strip.dragTo = strip.axis.frameAt(ImGui::GetIO().MousePos.x);
  return strip;
}
}  // namespace

bool plotFrames(const char* id, const std::vector<const std::vector<float>*>& series, const std::vector<Rgb>& colors,
                int numFrames, int frame, float height, const std::string& label, int& scrubTo,
                const PlotStyle& style) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const FrameStrip strip = frameStrip(id, numFrames, height);
  const ImVec2 p = strip.origin;
  const float w = strip.width;
  const FrameAxis& axis = strip.axis;
  const bool scrub = strip.dragTo >= 0;
  if (scrub) scrubTo = strip.dragTo;
  dl->AddRectFilled(p, ImVec2(p.x + w, p.y + height), IM_COL32(24, 26, 32, 255));
  const float textH = ImGui::GetTextLineHeight();
  const float rulerH = style.ruler ? textH + 5 : 0.0f;
  const float top = p.y + textH + 4, bottom = p.y + height - rulerH - 2;  // the title sits above the data
  const float plotH = std::max(4.0f, bottom - top);
  const int maxTicks = std::clamp(static_cast<int>(plotH / (textH + 6)), 1, 6);
  const AxisRange range = style.fixedUnit ? AxisRange{0.0, 1.0} : fitRange(series, style.includeZero, maxTicks);
  const double span = range.hi - range.lo > 0 ? range.hi - range.lo : 1.0;
  auto yOf = [&](double v) { return bottom - plotH * static_cast<float>((v - range.lo) / span); };
  // y ticks: faint grid lines, labels inside the right edge (the title is at the left; every plot keeps the full
  // width of the frame ruler).
  const double step = niceStep(range.lo, range.hi, maxTicks);
  for (double t : niceTicks(range.lo, range.hi, maxTicks)) {
    const float y = yOf(t);
    dl->AddLine(ImVec2(p.x, y), ImVec2(p.x + w, y), IM_COL32(255, 255, 255, 28), 1.0f);
    const std::string tl = tickLabel(t, step);
    const float tw = ImGui::CalcTextSize(tl.c_str()).x;
    dl->AddText(ImVec2(p.x + w - tw - 3, std::clamp(y - textH * 0.5f, top - textH * 0.5f, bottom - textH)),
                IM_COL32(150, 152, 162, 255), tl.c_str());
  }
  if (style.ruler && numFrames > 1) {
    const double fstep = std::max(1.0, niceStep(0, numFrames - 1, std::max(2, static_cast<int>(w / 70))));
    for (double f : niceTicks(0, numFrames - 1, std::max(2, static_cast<int>(w / 70)))) {
      if (std::fmod(f, fstep) != 0) continue;
      const float x = axis.x(f);
      dl->AddLine(ImVec2(x, bottom + 1), ImVec2(x, bottom + 5), IM_COL32(170, 172, 182, 255), 1.0f);
      const std::string fl = tickLabel(f, fstep);
      const float tw = ImGui::CalcTextSize(fl.c_str()).x;
      dl->AddText(ImVec2(std::clamp(x - tw * 0.5f, p.x, p.x + w - tw), bottom + 4), IM_COL32(150, 152, 162, 255),
                  fl.c_str());
    }
  }
  dl->PushClipRect(ImVec2(p.x, top - 1), ImVec2(p.x + w, bottom + 1), true);
  if (numFrames > 0)
    for (size_t k = 0; k < series.size(); ++k) {
      const auto& s = *series[k];
      const bool dashed = k < style.dashed.size() && style.dashed[k];
      ImVec2 prev;
      bool havePrev = false;
      for (int f = 0; f < numFrames && f < static_cast<int>(s.size()); ++f) {
        if (!std::isfinite(s[f])) {
          havePrev = false;
          continue;
        }
        const ImVec2 q(axis.x(f), yOf(s[f]));
        const bool gap = dashed && ((static_cast<int>(q.x - p.x) / 5) % 2 == 1);
        if (havePrev && !gap) dl->AddLine(prev, q, rgbU32(colors[k % colors.size()]), dashed ? 1.2f : 1.5f);
        prev = q;
        havePrev = true;
      }
    }
  dl->PopClipRect();
  if (numFrames > 0) {
    const float x = axis.x(frame);
    dl->AddLine(ImVec2(x, p.y), ImVec2(x, p.y + height), IM_COL32(255, 255, 255, 200), 1.0f);
  }
  dl->AddText(ImVec2(p.x + 4, p.y + 2), IM_COL32(200, 200, 210, 255), label.c_str());
  return scrub;
}

bool frameSlider(const char* id, int numFrames, int& frame, float height) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const FrameStrip strip = frameStrip(id, numFrames, height);
  const ImVec2 p = strip.origin;
  const float w = strip.width;
  const FrameAxis& axis = strip.axis;
  bool changed = false;
  if (strip.dragTo >= 0) {
    changed = strip.dragTo != frame;
    frame = strip.dragTo;
  }
  const bool hot = ImGui::IsItemHovered() || ImGui::IsItemActive();
  dl->AddRectFilled(p, ImVec2(p.x + w, p.y + height),
                    ImGui::GetColorU32(hot ? ImGuiCol_FrameBgHovered : ImGuiCol_FrameBg),
                    ImGui::GetStyle().FrameRounding);
  if (numFrames > 0) {
    const float x = axis.x(frame), half = std::max(3.0f, 0.5f * w / numFrames);
    dl->AddRectFilled(ImVec2(x - half, p.y + 1), ImVec2(x + half, p.y + height - 1),
                      ImGui::GetColorU32(ImGui::IsItemActive() ? ImGuiCol_SliderGrabActive : ImGuiCol_SliderGrab),
                      2.0f);
  }
  const std::string text = "frame " + std::to_string(frame);
  const ImVec2 ts = ImGui::CalcTextSize(text.c_str());
  dl->AddText(ImVec2(p.x + 0.5f * (w - ts.x), p.y + 0.5f * (height - ts.y)), ImGui::GetColorU32(ImGuiCol_Text),
              text.c_str());
  return changed;
}

bool timelineStrip(const TimelineModel& tl, int frame, float height, int& scrubTo) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(10.0f, ImGui::GetContentRegionAvail().x);
  ImGui::InvisibleButton("##strip", ImVec2(w, height));
  const int n = tl.numFrames;
  bool scrub = false;
  const FrameAxis axis{p.x, w, n};
  if (ImGui::IsItemActive() && n > 0) {
    scrubTo = axis.frameAt(ImGui::GetIO().MousePos.x);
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
    const float x = axis.x(f);
    dl->AddLine(ImVec2(x, p.y), ImVec2(x, p.y + 6), IM_COL32(255, 130, 40, 255), 1.0f);
  }
  if (n > 0) {
    const float x = axis.x(frame);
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
