#pragma once
// The length unit of a rig's coordinates, for exports whose format fixes one (glTF is in metres).

#include <string>

#include "core/formats/rig.h"
#include "core/util/enum_names.h"

namespace blendmap::core {

enum class RigUnit { Centimetre, Millimetre, Metre };
inline constexpr EnumNames<RigUnit, 3> kRigUnitNames{
    "rig unit", {{{RigUnit::Centimetre, "cm"}, {RigUnit::Millimetre, "mm"}, {RigUnit::Metre, "m"}}}};

/// "cm", "mm", "m".
const char* rigUnitName(RigUnit unit);
/// Parses "cm", "mm" or "m"; throws Error "unknown rig unit 'x' (use cm, mm or m)" otherwise.
RigUnit parseRigUnit(const std::string& text);
/// Metres per rig unit (0.01 for centimetres).
double metresPerUnit(RigUnit unit);

/// The unit that makes the neutral's bounding-box diagonal a plausible head (0.2 to 0.6 m): a diagonal under 3
/// reads as metres, under 100 as centimetres (ICT-FaceKit's head, neck and eyes span about 38 cm), else
/// millimetres. A guess: callers print it and let `--rig-unit` override it.
RigUnit guessRigUnit(const Rig& rig);

}  // namespace blendmap::core
