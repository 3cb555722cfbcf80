#include "ui/layout.h"

#include <algorithm>
#include <cmath>

namespace blendmap::ui {

StudioLayout computeLayout(int width, int height, float menuHeight, int numViews, const LayoutOptions& options) {
  StudioLayout l;
  l.top = menuHeight;
  l.left = std::min(options.leftWidth, width * 0.3f);
  l.right = std::min(options.rightWidth, width * 0.25f);
  l.bottom = std::min(options.bottomHeight, height * 0.35f);
  l.middleHeight = height - l.top - l.bottom;
  l.timelineWidth = std::floor(width * 0.6f);
  const int vx = static_cast<int>(l.left), vy = static_cast<int>(l.top);
  const int vw = static_cast<int>(width - l.left - l.right), vh = static_cast<int>(l.middleHeight);
  l.area = {vx, vy, vw, vh};
  const int strip = std::clamp(static_cast<int>(std::lround(options.metricsStrip)), 0, vh / 3);
  auto add = [&](int x, int w) {
    l.strips.push_back({x, vy, w, strip});
    l.views.push_back({x, vy + strip, w, vh - strip});
  };
  if (numViews == 2) {
    const int half = vw / 2;
    add(vx, half - 1);
    add(vx + half + 1, vw - half - 1);
  } else {
    add(vx, vw);
  }
  return l;
}

}  // namespace blendmap::ui
