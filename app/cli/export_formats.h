#pragma once
// The command-line options of the DCC exports (core/export/dcc_export.h), declared once for `blendmap export` and
// `blendmap retarget --export`.

#include <CLI/CLI.hpp>

#include "core/export/dcc_export.h"

namespace blendmap::app {

/// Declares --rig-unit, --channel-map, --anim-node and --split on a command.
void declareExportSettings(CLI::App& app, core::DccExportSettings& settings);

}  // namespace blendmap::app
