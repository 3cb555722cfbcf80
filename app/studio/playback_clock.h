#pragma once
// Playback: the shown frame follows a steady clock at the take's frame rate times the speed, so a slow UI frame
// drops take frames instead of slowing the take down. The clock is anchored at a (frame, time) pair whenever the
// frame is set by hand, playback starts, or the take loops; the frame at time t is then the anchor's frame plus
// the whole frames elapsed since the anchor's time.

#include "ui/ui_state.h"

namespace blendmap::studio {

class PlaybackClock {
 public:
  /// The transport the Timeline panel edits in place (frame, playing, loop, speed).
  ui::PlaybackState& state() { return state_; }
  const ui::PlaybackState& state() const { return state_; }

  /// At time `now` (seconds) of a take of `numFrames` frames at `fps`: moves the frame while playing (looping or
  /// stopping at the end) and keeps it inside the take.
  void advance(double now, int numFrames, double fps);
  /// Shows `frame` (clamped to the take) from `now` on.
  void setFrame(int frame, int numFrames, double now);
  /// Play or pause; playing from the last frame without loop starts over.
  void togglePlay(int numFrames, double now);
  /// Pauses and steps `delta` frames (wrapping when looping).
  void step(int delta, int numFrames, double now);
  /// Restarts the clock at the current frame.
  void anchor(double now);

 private:
  ui::PlaybackState state_;
  int anchorFrame_ = 0;
  double anchorTime_ = 0.0;
};

}  // namespace blendmap::studio
