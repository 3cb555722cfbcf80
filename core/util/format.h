#pragma once
// One number through a printf format, for messages, reports and labels ("%.3g", "%.1f GB"): the one place that
// sizes the buffer, so no caller writes its own snprintf.

#include <string>

namespace blendmap::core {

/// `format` holds exactly one double conversion (%f, %g, %e with flags and precision); e.g. fmt("%.3g", 0.12345)
/// is "0.123". Output longer than 63 characters is cut.
std::string fmt(const char* format, double v);

}  // namespace blendmap::core
