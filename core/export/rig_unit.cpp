#include "core/export/rig_unit.h"

#include "core/util/error.h"

namespace blendmap::core {

const char* rigUnitName(RigUnit unit) {
  return kRigUnitNames.name(unit).data();  // the table's names are string literals
}

RigUnit parseRigUnit(const std::string& text) {
  return kRigUnitNames.parse(text);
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
