#include "support/test_support.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

namespace blendmap::test {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TempDir::TempDir(const std::string& tag) {
  std::random_device rd;
  path_ =
      std::filesystem::temp_directory_path() / (tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string TempDir::write(const std::string& name, const std::string& text) const {
  const std::string path = str(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

namespace {
// The CLI caches parsed rigs (core/formats/rig_cache.h) in ~/.cache/blendmap by default; tests must not write
// there. Unless the caller chose a folder, every test process (and the CLIs it runs) uses its own, removed at exit.
struct TestRigCache {
  std::filesystem::path dir;
  TestRigCache() {
    if (std::getenv("BLENDMAP_CACHE_DIR")) return;
    std::random_device rd;
    dir = std::filesystem::temp_directory_path() /
          ("blendmap-test-rig-cache-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    ::setenv("BLENDMAP_CACHE_DIR", dir.c_str(), 1);
  }
  ~TestRigCache() {
    std::error_code ec;
    if (!dir.empty()) std::filesystem::remove_all(dir, ec);
  }
} testRigCache;
}  // namespace

CommandResult runCommand(const std::string& command) {
  CommandResult r;
  std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  int status = ::pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string cliPath() {
  return BLENDMAP_CLI;
}

CommandResult runCli(const std::string& args) {
  return runCommand(std::string("'") + BLENDMAP_CLI + "' " + args);
}

CommandResult synthWorkedExample(const std::string& data, const std::string& outDir) {
  return runCli("synth --rig '" + data + "/ict-facekit' --curves '" + data + "/livelink/take_60fps.csv' --out '" +
                outDir +
                "' --markers 100 --candidates 0-9408 --noise 0.03 --occlusion 0.01 --head-motion --unit-scale 10 "
                "--seed 1 --quiet");
}

bool haveStudio() {
  return std::string(BLENDMAP_STUDIO_BIN).size() > 0;
}

CommandResult runStudioWithoutDisplay(const std::string& args) {
  if (!haveStudio()) return {-1, "blendmap-studio is not built (BLENDMAP_BUILD_STUDIO=OFF)"};
  return runCommand(std::string("env -u DISPLAY -u WAYLAND_DISPLAY '") + BLENDMAP_STUDIO_BIN + "' " + args);
}

std::string sharedDataDir() {
  // ../shared/data beside the project's root, unless BLENDMAP_SHARED_DATA points elsewhere (a clone in another
  // place can still run the real-data tests).
  std::error_code ec;
  const char* env = std::getenv("BLENDMAP_SHARED_DATA");
  std::filesystem::path p(env && *env ? env : BLENDMAP_SHARED_DATA);
  if (std::filesystem::is_directory(p / "ict-facekit", ec)) return std::filesystem::canonical(p, ec).string();
  return "";
}

std::string sourceDir() {
  return BLENDMAP_SOURCE_DIR;
}

std::vector<std::string> listFiles(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec))
    out.push_back(std::filesystem::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace blendmap::test
