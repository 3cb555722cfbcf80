#include "core/export/rig_unit.h"

#include "core/util/error.h"

namespace blendmap::core {

const char* rigUnitName(RigUnit unit) {
  switch (unit) {
    case RigUnit::Centimetre:
      return "cm";
    case RigUnit::Millimetre:
      return "mm";
    case RigUnit::Metre:
      return "m";
  }
  return "?";
}

RigUnit parseRigUnit(const std::string& text) {
  if (text == "cm") return RigUnit::Centimetre;
  if (text == "mm") return RigUnit::Millimetre;
  if (text == "m") return RigUnit::Metre;
  throw Error("unknown rig unit '" + text + "'; use cm, mm or m");
}

double metresPerUnit(RigUnit unit) {
  switch (unit) {
    case RigUnit::Centimetre:
      return 0.01;
    case RigUnit::Millimetre:
      return 0.001;
    case RigUnit::Metre:
      return 1.0;
  }
  return 1.0;
}

RigUnit guessRigUnit(const Rig& rig) {
  const double d = rig.diagonal();
  if (d < 3.0) return RigUnit::Metre;
  if (d < 100.0) return RigUnit::Centimetre;
  return RigUnit::Millimetre;
}

}  // namespace blendmap::core
