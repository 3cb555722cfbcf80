#pragma once
// The colours of the studio and of the `blendmap eval` figures, in one place (no GL, no ImGui, no core: a layer of
// its own that app/studio and app/eval both link).
//
// Continuous values use viridis (perceptually uniform, readable in grey) for weights and cividis (also readable by
// red-green colour-blind viewers, and unlike the weights' ramp) for errors. Categories come in two kinds:
//  - pose sets on a face (the studio's colouring, its legend, and eval's figures): a set's colour is a function of
//    the set itself, never of the order sets were seen in. poseSetKey() names a set by its poses (not by a label
//    numbering), the key hashes to a preferred slot of a fixed palette of kPoseSetSlots colours spread apart in
//    OKLab (farthest-point sampling of the sRGB gamut, leaving out greys, the skin, very dark and very light
//    colours), and poseSetColor(key) is that slot's colour: what eval's figures use, with no shared state.
//    PoseSetColors resolves clashes among the sets on screen at once: two sets there wanting the same slot would
//    look alike, and so would two within kClashDistance, so the one of lower priority (a fixed order of the keys'
//    hashes) moves to its next slot that clashes with none (else its next free one).
//    Resolution depends only on the collection of sets on screen, so a set has the same colour in every run, in
//    both compare panes (they resolve together) and in every legend; it changes only while a set of higher priority
//    that wants its slot (or one near it) is on screen with it. With at most kPoseSetSlots sets on screen every two
//    of them are at least minPoseSetDistance() apart; with few of them, at least kClashDistance.
//  - lines of a plot (eval's figures, the studio's curves): lineColor(i), sixteen high-contrast colours (Tableau 10
//    first), cycling.
// Float colours are the display's RGB in [0, 1], the same type as ui::Rgb (the studio draws them as they are, with
// no sRGB framebuffer, so the perceptual functions below read them as sRGB); 8-bit colours are for the PNG rasters.

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace blendmap::palette {

/// Linear RGB in [0, 1] (what OpenGL and ImGui take).
using Color = std::array<float, 3>;

/// 8-bit RGB (what the eval figures' rasters take).
struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
};

/// Viridis at t in [0, 1] (clamped; NaN as 0).
Color viridis(float t);
/// Errors: cividis, dark blue (0) through grey to yellow (1), clamped; NaN as 0.
Color errorRamp(float t);
/// The skin grey of vertices no colouring applies to.
Color skinColor();
/// The flips colouring: a feature whose pose set changed since the previous frame, one that kept it, and the first
/// frame (nothing to compare with).
Color flipChangedColor();
Color flipSameColor();
Color flipFirstColor();

/// A colour as 8-bit RGB (rounded, clamped).
Rgb8 toRgb8(const Color& c);
/// The i-th line of a plot (cycling, negative i too).
Rgb8 lineColor(int i);
/// lineColor(i) as a float colour.
Color lineColorF(int i);

/// OKLab coordinates (L, a, b) of a display colour read as sRGB.
std::array<double, 3> oklab(const Color& c);
/// Perceptual distance: Euclidean in OKLab (about 0.02 is just noticeable; the pose-set slots are >= 0.09 apart).
double perceptualDistance(const Color& a, const Color& b);
/// WCAG relative luminance of a display colour read as sRGB (0 black, 1 white).
double relativeLuminance(const Color& c);
/// An outline that stands out on `under`: near-black on light colours, near-white on dark ones (whichever has the
/// larger WCAG contrast ratio).
Color contrastOutline(const Color& under);

/// A pose set's identity from its poses (rig pose indices, any order): the bit mask of the poses when both are below
/// 64 (as eval's figures key the sets of PoseSetFrame), otherwise a tagged pair.
uint64_t poseSetKey(int poseA, int poseB);

/// Size of the pose-set palette.
inline constexpr int kPoseSetSlots = 48;
/// Two sets on screen nearer than this (OKLab) clash while a farther free slot exists.
inline constexpr double kClashDistance = 0.15;
/// Colour of palette slot s in [0, kPoseSetSlots).
Color poseSetSlotColor(int slot);
/// The smallest perceptual distance between two palette slots (what PoseSetColors guarantees on screen).
double minPoseSetDistance();
/// The slot a set prefers (a hash of its key).
int preferredSlot(uint64_t key);
/// A set's own colour, its preferred slot's: the same everywhere without shared state (eval's figures).
Color poseSetColor(uint64_t key);

/// Pose-set colours with clashes among the sets on screen at once resolved (see the file comment).
class PoseSetColors {
 public:
  /// Assigns slots to the sets on screen (any order, repeats allowed). True when any set's colour changed.
  bool resolve(std::vector<uint64_t> onScreen);
  /// The colour of a set: its resolved slot's when on screen, else its own (poseSetColor).
  Color color(uint64_t key) const;
  /// The slot of a set (resolved when on screen, else preferred).
  int slot(uint64_t key) const;
  /// Sets on screen at the last resolve().
  int onScreen() const { return static_cast<int>(slots_.size()); }
  void clear() { slots_.clear(), resolvedKeys_.clear(); }

 private:
  std::unordered_map<uint64_t, int> slots_;
  std::vector<uint64_t> resolvedKeys_;  ///< sorted, unique: what slots_ was resolved for
};

}  // namespace blendmap::palette
