#include "app/cli/export_formats.h"

#include "app/options/option_spec.h"
#include "core/export/rig_unit.h"

namespace blendmap::app {

void declareExportSettings(CLI::App& a, core::DccExportSettings& settings) {
  using namespace options;
  add(a,
      ChoiceOption{"rig-unit", "", core::kRigUnitNames.names(), "the rig's length unit (glb)",
                   "guessed from the head's size"},
      settings.rigUnit);
  add(a,
      TextOption{"channel-map", "PATH",
                 "livelink: JSON of ARKit name <- rig pose(s), gain, offset, clamp (see core/export/livelink_export.h)",
                 "ARKit and ICT-style _L/_R names"},
      settings.channelMap);
  add(a, TextOption{"anim-node", "NAME", "anim: the Maya blendShape node the curves are for", "blendShape1"},
      settings.animNode);
}

}  // namespace blendmap::app
