#include "app/studio/playback_clock.h"

#include <algorithm>
#include <cmath>

namespace blendmap::studio {

void PlaybackClock::advance(double now, int nf, double takeFps) {
  if (state_.playing) {
    const double fps = takeFps * std::max(0.05, state_.speed);
    int f = anchorFrame_ + static_cast<int>(std::floor((now - anchorTime_) * fps));
    if (f >= nf) {
      if (state_.loop) {
        f %= nf;
        anchorFrame_ = f;
        anchorTime_ = now;
      } else {
        f = nf - 1;
        state_.playing = false;
      }
    }
    state_.frame = f;
  }
  state_.frame = std::clamp(state_.frame, 0, nf - 1);
}

void PlaybackClock::setFrame(int frame, int nf, double now) {
  state_.frame = std::clamp(frame, 0, nf - 1);
  anchor(now);
}

void PlaybackClock::togglePlay(int nf, double now) {
  state_.playing = !state_.playing;
  if (state_.playing && state_.frame >= nf - 1 && !state_.loop) state_.frame = 0;
  anchor(now);
}

void PlaybackClock::step(int delta, int nf, double now) {
  state_.playing = false;
  int f = state_.frame + delta;
  if (state_.loop) f = ((f % nf) + nf) % nf;
  setFrame(f, nf, now);
}

void PlaybackClock::anchor(double now) {
  anchorFrame_ = state_.frame;
  anchorTime_ = now;
}

}  // namespace blendmap::studio
