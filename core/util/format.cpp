#include "core/util/format.h"

#include <cstdio>

namespace blendmap::core {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace blendmap::core
