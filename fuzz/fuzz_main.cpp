// The libFuzzer entry point of one target, compiled once per target with BLENDMAP_FUZZ_TARGET="<name>" (see
// fuzz/CMakeLists.txt). core::Error is the expected outcome for bad input; any other exception is reported with its
// message and aborts, so libFuzzer records the input as a crash (as it does sanitizer reports and timeouts).

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "core/util/error.h"
#include "fuzz/fuzz_checks.h"

#ifndef BLENDMAP_FUZZ_TARGET
#error "BLENDMAP_FUZZ_TARGET must name the target"
#endif

namespace {
const blendmap::fuzz::FuzzTarget* target() {
  static const blendmap::fuzz::FuzzTarget* t = [] {
    const auto* found = blendmap::fuzz::findFuzzTarget(BLENDMAP_FUZZ_TARGET);
    if (!found) {
      std::fprintf(stderr, "fuzz: no target named %s\n", BLENDMAP_FUZZ_TARGET);
      std::abort();
    }
    return found;
  }();
  return t;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    target()->check(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const blendmap::core::Error&) {
    // Rejected with a message: what bad input should get.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_%s: uncaught exception (not core::Error): %s\n", BLENDMAP_FUZZ_TARGET, e.what());
    std::abort();
  }
  return 0;
}
