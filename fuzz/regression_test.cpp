// Every fuzz target over every kept input (fuzz/regressions/<target>/*: the crashes of issue 10 and whatever the
// fuzzers found since; fuzz/corpus/<target>/*: the seeds), in the normal build and in the sanitizer build. An
// input passes when its check ends in success or a core::Error; any other exception fails it, and a crash, a
// sanitizer report or a hang (CTest's timeout) fails its test process. So that an absurd allocation fails
// quickly instead of taking the machine's memory, the address space is capped at 2 GB, the fuzzers' -rss_limit_mb
// (under AddressSanitizer, which reserves terabytes of shadow memory, its allocator's size and RSS limits do this
// instead).

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "fuzz/fuzz_checks.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BLENDMAP_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define BLENDMAP_ASAN 1
#endif

#ifdef BLENDMAP_ASAN
extern "C" const char* __asan_default_options() {
  return "max_allocation_size_mb=2048:hard_rss_limit_mb=3072";
}
#endif

namespace blendmap::fuzz {
namespace {

namespace fs = std::filesystem;

struct Input {
  std::string target;
  std::string path;
  std::string name;  ///< "<kind>_<target>_<file>", for the test name
};

[[maybe_unused]] const int kMemoryCap = [] {
#ifndef BLENDMAP_ASAN
  rlimit limit{};
  limit.rlim_cur = limit.rlim_max = rlim_t(2) << 30;
  setrlimit(RLIMIT_AS, &limit);
#endif
  return 0;
}();

std::vector<Input> inputs() {
  std::vector<Input> out;
  for (const char* kind : {"regressions", "corpus"}) {
    for (const FuzzTarget& t : fuzzTargets()) {
      const fs::path dir = fs::path(BLENDMAP_FUZZ_DIR) / kind / t.name;
      std::error_code ec;
      if (!fs::is_directory(dir, ec)) continue;
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) {
        std::string name = std::string(kind == std::string("corpus") ? "seed" : "regression") + "_" + t.name + "_" +
                           f.filename().string();
        for (char& c : name)
          if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        out.push_back({t.name, f.string(), name});
      }
    }
  }
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Test names say which input; the parameter prints as its path (not as bytes).
void PrintTo(const Input& in, std::ostream* os) {
  *os << in.target << "/" << fs::path(in.path).filename().string();
}

class FuzzInput : public ::testing::TestWithParam<Input> {};

TEST_P(FuzzInput, EndsInSuccessOrError) {
  const Input& in = GetParam();
  const FuzzTarget* t = findFuzzTarget(in.target);
  ASSERT_NE(t, nullptr);
  const std::string data = slurp(in.path);
  ASSERT_FALSE(data.empty() && fs::file_size(in.path) > 0) << "cannot read " << in.path;
  try {
    t->check(data);
  } catch (const core::Error& e) {
    std::cout << "rejected: " << e.what() << "\n";
  } catch (const std::exception& e) {
    FAIL() << in.path << ": an exception other than core::Error: " << e.what();
  }
}

std::string inputName(const ::testing::TestParamInfo<Input>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Kept, FuzzInput, ::testing::ValuesIn(inputs()), inputName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(FuzzInput);

TEST(FuzzInputs, EveryTargetHasSeeds) {
  for (const FuzzTarget& t : fuzzTargets()) {
    const fs::path dir = fs::path(BLENDMAP_FUZZ_DIR) / "corpus" / t.name;
    std::error_code ec;
    EXPECT_TRUE(fs::is_directory(dir, ec) && !fs::is_empty(dir, ec)) << "no seed corpus in " << dir;
  }
}

TEST(FuzzInputs, RigFolderPackingRoundTrips) {
  const std::vector<PackedFile> files = {
      {"Neutral.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ""},
      {"smile.obj", "v 0 0 1\n", ""},
      {"loop.obj", "", "loop.obj"},
  };
  const std::vector<PackedFile> back = unpackRigFolder(packRigFolder(files));
  ASSERT_EQ(back.size(), files.size());
  for (size_t k = 0; k < files.size(); ++k) {
    EXPECT_EQ(back[k].name, files[k].name);
    EXPECT_EQ(back[k].text, files[k].text);
    EXPECT_EQ(back[k].linkTarget, files[k].linkTarget);
  }
  // No markers: the whole input is the neutral; hostile names are reduced to plain file names.
  EXPECT_EQ(unpackRigFolder("v 1 2 3\n")[0].name, "neutral.obj");
  EXPECT_EQ(unpackRigFolder("#file ../../etc/passwd\nx\n")[0].name, "etcpasswd");
}

}  // namespace
}  // namespace blendmap::fuzz
