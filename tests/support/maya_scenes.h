#pragma once
// Hand-written Maya ASCII scenes for the take reader's tests and the fuzzer's seeds (one copy, so a seed is exactly
// the scene the tests read).

#include <string>

namespace blendmap::test {

/// The first lines of every scene here: the version, requires, units (centimetres, film time) and a fileInfo.
extern const char* const kMayaSceneHeader;

/// Two markers (Nose, Chin) under a MoCap group, 4 keys each at 0.4 film frames (60 Hz), with a camera whose
/// translate is animated too, a script string full of semicolons and quotes, and key lists wrapped and split.
std::string twoMarkerMayaScene();

}  // namespace blendmap::test
