#include "core/math/kernels.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/util/error.h"

namespace blendmap::core::simd {

namespace {

bool cpuHas(Level level) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  switch (level) {
    case Level::Generic:
      return true;
    case Level::Avx2:
      return __builtin_cpu_supports("avx2");
    case Level::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
  }
  return false;
#else
  return level == Level::Generic;
#endif
}

const Kernels* table(Level level) {
  switch (level) {
    case Level::Generic:
      return &genericKernels();
    case Level::Avx2:
      return avx2Kernels();
    case Level::Avx512:
      return avx512Kernels();
  }
  return nullptr;
}

Level bestLevel() {
  if (const char* env = std::getenv("BLENDMAP_SIMD")) {
    for (Level l : {Level::Generic, Level::Avx2, Level::Avx512})
      if (std::strcmp(env, levelName(l)) == 0 && supported(l)) return l;
  }
  for (Level l : {Level::Avx512, Level::Avx2})
    if (supported(l)) return l;
  return Level::Generic;
}

std::atomic<int> active{-1};

}  // namespace

const char* levelName(Level level) {
  switch (level) {
    case Level::Generic:
      return "generic";
    case Level::Avx2:
      return "avx2";
    case Level::Avx512:
      return "avx512";
  }
  return "?";
}

bool supported(Level level) {
  return table(level) != nullptr && cpuHas(level);
}

const Kernels& kernels(Level level) {
  if (!supported(level)) throw Error(std::string("SIMD level ") + levelName(level) + " is not available here");
  return *table(level);
}

Level activeLevel() {
  int a = active.load(std::memory_order_acquire);
  if (a < 0) {
    a = static_cast<int>(bestLevel());
    active.store(a, std::memory_order_release);
  }
  return static_cast<Level>(a);
}

void setLevel(Level level) {
  kernels(level);  // throws when unavailable
  active.store(static_cast<int>(level), std::memory_order_release);
}

const Kernels& kernels() {
  return *table(activeLevel());
}

}  // namespace blendmap::core::simd
