#include "core/util/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/util/error.h"

namespace fs = std::filesystem;

namespace blendmap::core {

namespace {
std::string uniqueSuffix() {
  static std::atomic<int> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

void writeStream(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot write: " + std::strerror(errno) + " (is the folder writable?)");
  writer(out);
  out.flush();
  if (!out) throw Error(path + ": write failed (disk full?)");
}
}  // namespace

void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  fs::path target(path);
  fs::path dir = target.parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw Error(path + ": cannot write: the folder " + dir.string() + " does not exist");
  fs::path tmp = dir / ("." + target.filename().string() + ".tmp-" + uniqueSuffix());
  try {
    writeStream(tmp.string(), writer);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot replace the file: " + ec.message());
  }
}

void writeFileAtomic(const std::string& path, const std::string& bytes) {
  writeFileAtomic(path, [&](std::ostream& o) { o.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

OutputStaging::OutputStaging(std::string outDir) : outDir_(std::move(outDir)) {
  if (outDir_.empty()) throw Error("no output folder given (use --out <dir>)");
  std::error_code ec;
  fs::path out(outDir_);
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw Error(outDir_ + ": exists and is not a folder; choose another --out");
  fs::path parent = fs::absolute(out, ec).parent_path();
  if (!fs::is_directory(parent, ec))
    throw Error(outDir_ + ": cannot create the output folder because " + parent.string() + " does not exist");
  fs::path stage = parent / ("." + fs::absolute(out).filename().string() + ".staging-" + uniqueSuffix());
  fs::create_directory(stage, ec);
  if (ec) throw Error(outDir_ + ": cannot create a staging folder in " + parent.string() + ": " + ec.message());
  stageDir_ = stage.string();
}

OutputStaging::~OutputStaging() {
  std::error_code ec;
  if (!stageDir_.empty()) fs::remove_all(stageDir_, ec);
}

void OutputStaging::write(const std::string& name, const std::string& bytes) {
  write(name, [&](std::ostream& o) { o.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

void OutputStaging::write(const std::string& name, const std::function<void(std::ostream&)>& writer) {
  if (committed_) throw Error("internal: write after commit");
  writeStream((fs::path(stageDir_) / name).string(), writer);
  names_.push_back(name);
}

void OutputStaging::commit() {
  std::error_code ec;
  fs::path out(outDir_);
  if (!fs::exists(out, ec)) {
    // A fresh folder appears in one rename, complete.
    fs::rename(stageDir_, out, ec);
    if (!ec) {
      stageDir_.clear();
      committed_ = true;
      return;
    }
    fs::create_directories(out, ec);
    if (ec) throw Error(outDir_ + ": cannot create the output folder: " + ec.message());
  }
  // Existing folder: each file is replaced by a rename, so every file is either old or new, never torn.
  for (const auto& name : names_) {
    fs::rename(fs::path(stageDir_) / name, out / name, ec);
    if (ec) throw Error((out / name).string() + ": cannot move the result into place: " + ec.message());
  }
  committed_ = true;
  fs::remove_all(stageDir_, ec);
  stageDir_.clear();
}

}  // namespace blendmap::core
