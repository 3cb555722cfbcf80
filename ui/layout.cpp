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
  if (numViews == 2) {
    const int half = vw / 2;
    l.views.push_back({vx, vy, half - 1, vh});
    l.views.push_back({vx + half + 1, vy, vw - half - 1, vh});
  } else {
    l.views.push_back({vx, vy, vw, vh});
  }
  return l;
}

}  // namespace blendmap::ui
