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
  add(a,
      TextOption{"split", "KIND",
                 "glb: split shapes instead of the rig's poses. features = one shape pose@marker per feature and "
                 "pose the take uses, keyed by the feature's weight (plays back as mesh.pc2 exactly); regions[:K] = "
                 "K regions of features (default 12), one re-fitted weight per region and pose (residual printed)",
                 "off: the rig's poses keyed by the rig curves"},
      settings.split);
}

}  // namespace blendmap::app
