#include "core/util/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/util/error.h"

namespace fs = std::filesystem;

namespace blendmap::core {

namespace {
constexpr const char* kSetPrefix = ".blendmap-set-";
constexpr const char* kCurrent = ".blendmap-current";
constexpr const char* kLinkPrefix = ".blendmap-link.tmp-";
constexpr unsigned kRenameExchange = 2;  // RENAME_EXCHANGE of <linux/fs.h>

std::string uniqueSuffix() {
  static std::atomic<int> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

std::string errnoText(int e) {
  return std::strerror(e);
}

void writeStream(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot write: " + std::strerror(errno) + " (is the folder writable?)");
  writer(out);
  out.flush();
  if (!out) throw Error(path + ": write failed (disk full?)");
}

/// Swaps two paths atomically (Linux renameat2 RENAME_EXCHANGE). -1 with errno when it cannot.
int exchangePaths(const std::string& a, const std::string& b) {
#ifdef SYS_renameat2
  return static_cast<int>(::syscall(SYS_renameat2, AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), kRenameExchange));
#else
  errno = ENOSYS;
  return -1;
#endif
}

/// Opens a folder and takes an exclusive flock on it; -1 with errno when it cannot (EWOULDBLOCK: another process
/// holds it, so the folder belongs to a live run).
int lockFolder(const std::string& dir, bool wait) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return -1;
  if (::flock(fd, LOCK_EX | (wait ? 0 : LOCK_NB)) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return -1;
  }
  return fd;
}

/// Removes the folders of `dir` whose names `stale` accepts and that no live process has locked.
void removeUnlocked(const fs::path& dir, const std::function<bool(const std::string&)>& stale) {
  std::error_code ec;
  std::vector<fs::path> candidates;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (stale(it->path().filename().string())) candidates.push_back(it->path());
  for (const auto& p : candidates) {
    const int fd = lockFolder(p.string(), false);
    if (fd < 0) continue;  // locked by a live run, or not a folder
    fs::remove_all(p, ec);
    ::close(fd);
  }
}

bool isMountRoot(const fs::path& p) {
#ifdef STATX_ATTR_MOUNT_ROOT
  struct statx sx;
  if (::statx(AT_FDCWD, p.c_str(), 0, STATX_BASIC_STATS, &sx) == 0 && (sx.stx_attributes_mask & STATX_ATTR_MOUNT_ROOT))
    return (sx.stx_attributes & STATX_ATTR_MOUNT_ROOT) != 0;
#endif
  struct stat a, b;
  if (::stat(p.c_str(), &a) != 0 || ::stat(p.parent_path().c_str(), &b) != 0) return false;
  return a.st_dev != b.st_dev;
}

/// Whether every entry under `dir` (but the top-level names in `skip`) can be carried into a sibling folder: only
/// files, folders and symlinks, all on the device `dev` (a nested mount must not move, nor be deleted with the old
/// folder).
bool carriable(const fs::path& dir, dev_t dev, const std::vector<std::string>& skip) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (std::find(skip.begin(), skip.end(), it->path().filename().string()) != skip.end()) continue;
    struct stat st;
    if (::lstat(it->path().c_str(), &st) != 0) return false;
    if (S_ISLNK(st.st_mode)) continue;
    if (st.st_dev != dev) return false;
    if (S_ISDIR(st.st_mode)) {
      if (!carriable(it->path(), dev, {})) return false;
    } else if (!S_ISREG(st.st_mode)) {
      return false;
    }
  }
  return !ec;
}

/// Hard-links (or copies) every entry of `from` but the top-level names in `skip` into `to`, folders recreated.
void carryOver(const fs::path& from, const fs::path& to, const std::vector<std::string>& skip) {
  std::error_code ec;
  for (fs::directory_iterator it(from, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    const fs::path dst = to / name;
    const fs::file_status st = it->symlink_status();
    std::error_code e;
    if (fs::is_symlink(st)) {
      fs::copy_symlink(it->path(), dst, e);
    } else if (fs::is_directory(st)) {
      fs::create_directory(dst, it->path(), e);
      if (!e) carryOver(it->path(), dst, {});
    } else if (::link(it->path().c_str(), dst.c_str()) != 0) {
      fs::copy_file(it->path(), dst, e);  // no hard links here (EPERM, EMLINK): a copy
    }
    if (e) throw Error(it->path().string() + ": cannot carry this file over into the new results: " + e.message());
  }
  if (ec) throw Error(from.string() + ": cannot list the output folder: " + ec.message());
}

/// Makes `link` a symlink to `target` atomically (a temporary link renamed over it).
void replaceWithSymlink(const fs::path& link, const std::string& target) {
  const fs::path tmp = link.parent_path() / (kLinkPrefix + uniqueSuffix());
  if (::symlink(target.c_str(), tmp.c_str()) != 0 || ::rename(tmp.c_str(), link.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw Error(link.string() + ": cannot link it to the new results: " + errnoText(e));
  }
}

std::string readSymlink(const fs::path& p) {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink(p.c_str(), buf, sizeof buf);
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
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

void prepareOutputFolder(const std::string& dir) {
  if (dir.empty()) throw Error("no output folder given (use --out <dir>)");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the output folder: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw Error(dir + ": exists and is not a folder; choose another --out");
  const std::string probe = (fs::path(dir) / (".blendmap-write-test-" + uniqueSuffix())).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw Error(dir + ": cannot write in the output folder: " + errnoText(errno) + "; choose another --out");
  ::close(fd);
  ::unlink(probe.c_str());
}

bool samePath(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  const fs::path pa = fs::weakly_canonical(fs::absolute(a), ea), pb = fs::weakly_canonical(fs::absolute(b), eb);
  return (ea ? fs::absolute(a).lexically_normal() : pa) == (eb ? fs::absolute(b).lexically_normal() : pb);
}

OutputStaging::OutputStaging(std::string outDir) : outDir_(std::move(outDir)) {
  if (outDir_.empty()) throw Error("no output folder given (use --out <dir>)");
  std::error_code ec;
  fs::path out = fs::absolute(outDir_, ec).lexically_normal();
  if (!out.has_filename() && out.has_parent_path()) out = out.parent_path();  // "out/" -> "out"
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw Error(outDir_ + ": exists and is not a folder; choose another --out");
  const bool exists = fs::is_directory(out, ec);
  if (exists) out = fs::canonical(out, ec);  // a symlink to a folder: the results go into the folder it names
  const fs::path parent = out.parent_path();
  if (!fs::is_directory(parent, ec))
    throw Error(outDir_ + ": cannot create the output folder because " + parent.string() + " does not exist");
  target_ = out.string();
  versioned_ = exists && (fs::is_symlink(out / kCurrent, ec) || isMountRoot(out));
  if (!versioned_) {
    const std::string prefix = "." + out.filename().string() + ".staging-";
    removeUnlocked(parent, [&](const std::string& n) { return n.rfind(prefix, 0) == 0; });
    try {
      createStage((parent / prefix).string());
    } catch (const Error&) {
      if (!exists) throw;
      versioned_ = true;  // the parent is not writable, the output folder may be: stage inside it
    }
  }
  if (versioned_) {
    const std::string current = readSymlink(out / kCurrent);
    removeUnlocked(out, [&](const std::string& n) { return n.rfind(kSetPrefix, 0) == 0 && n != current; });
    // Temporary links of a run killed between creating and renaming one.
    for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().filename().string().rfind(kLinkPrefix, 0) == 0 && fs::is_symlink(it->symlink_status()))
        ::unlink(it->path().c_str());
    createStage((out / kSetPrefix).string());
  }
}

void OutputStaging::createStage(const std::string& prefix) {
  // mkdir, then lock. Between the two another run may take the folder for stale and remove it; the lock then
  // waits for that run, and the check below sees the folder gone and starts again with a new name.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string path = prefix + uniqueSuffix();
    if (::mkdir(path.c_str(), 0777) != 0) {
      if (errno == EEXIST) continue;
      throw Error(outDir_ + ": cannot create a staging folder " + path + ": " + errnoText(errno));
    }
    const int fd = lockFolder(path, true);
    if (fd < 0) continue;
    struct stat a, b;
    if (::fstat(fd, &a) == 0 && ::lstat(path.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev &&
        a.st_nlink > 0) {
      stageDir_ = path;
      lockFd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw Error(outDir_ + ": cannot create a staging folder (another run keeps removing it?)");
}

void OutputStaging::removeStage() {
  std::error_code ec;
  if (!stageDir_.empty()) fs::remove_all(stageDir_, ec);
  stageDir_.clear();
  if (lockFd_ >= 0) ::close(lockFd_);
  lockFd_ = -1;
}

OutputStaging::~OutputStaging() {
  if (!committed_) removeStage();
}

void OutputStaging::write(const std::string& name, const std::string& bytes) {
  write(name, [&](std::ostream& o) { o.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

void OutputStaging::write(const std::string& name, const std::function<void(std::ostream&)>& writer) {
  if (committed_) throw Error("internal: write after commit");
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.rfind(".blendmap-", 0) == 0)
    throw Error("internal: '" + name + "' is not a plain output file name");
  writeStream((fs::path(stageDir_) / name).string(), writer);
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
}

void OutputStaging::commit() {
  if (committed_) throw Error("internal: commit twice");
  // Refuse before anything changes: a staged name that is a folder in the output would have to be deleted.
  for (const auto& name : names_) {
    struct stat st;
    const fs::path p = fs::path(target_) / name;
    if (::lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw Error(p.string() + ": is a folder, so the result file of that name cannot replace it; move it away");
  }
  if (versioned_)
    commitVersioned();
  else
    commitSwap();
  committed_ = true;
  removeStage();  // after an exchange the staging path holds the old folder
}

void OutputStaging::commitSwap() {
  const fs::path out(target_), stage(stageDir_);
  struct stat st;
  if (::lstat(out.c_str(), &st) != 0) {
    // A fresh folder appears in one rename, complete.
    if (::rename(stage.c_str(), out.c_str()) == 0) {
      stageDir_.clear();
      return;
    }
    if (errno != EEXIST && errno != ENOTEMPTY)
      throw Error(outDir_ + ": cannot create the output folder: " + errnoText(errno));
    if (::lstat(out.c_str(), &st) != 0) throw Error(outDir_ + ": cannot create the output folder");
  }
  if (!carriable(out, st.st_dev, names_)) {
    // A nested mount, a FIFO or a device cannot move with the folder: leave every entry where it is.
    restageInPlace();
    commitVersioned();
    return;
  }
  carryOver(out, stage, names_);
  ::chmod(stage.c_str(), st.st_mode & 07777);
  if (exchangePaths(stage.string(), out.string()) == 0) return;  // the staging path now holds the old folder
  const int e = errno;
  if (e == EINVAL || e == ENOSYS || e == EOPNOTSUPP) {
    // No exchange on this file system: the old folder aside (a name the next run's cleanup recognises), then in.
    const std::string aside = stageDir_ + ".old";
    if (::rename(out.c_str(), aside.c_str()) != 0)
      throw Error(outDir_ + ": cannot move the old results aside: " + errnoText(errno));
    if (::rename(stage.c_str(), out.c_str()) != 0) {
      const int e2 = errno;
      ::rename(aside.c_str(), out.c_str());
      throw Error(outDir_ + ": cannot move the results into place: " + errnoText(e2));
    }
    std::error_code ec;
    fs::remove_all(aside, ec);
    return;
  }
  if (e == EXDEV || e == EBUSY) {
    // The folder itself cannot move (a mount point the checks above missed): stage inside it instead. The
    // carried-over links are dropped with the sibling staging folder.
    restageInPlace();
    commitVersioned();
    return;
  }
  throw Error(outDir_ + ": cannot move the results into place: " + errnoText(e));
}

void OutputStaging::restageInPlace() {
  const std::string sibling = stageDir_;
  const int siblingLock = lockFd_;
  lockFd_ = -1;
  versioned_ = true;
  createStage((fs::path(target_) / kSetPrefix).string());
  for (const auto& name : names_) {
    std::error_code ec;
    fs::path from = fs::path(sibling) / name, to = fs::path(stageDir_) / name;
    fs::rename(from, to, ec);
    if (ec) {
      ec.clear();
      fs::copy_file(from, to, ec);  // across file systems: a copy
    }
    if (ec) throw Error((fs::path(target_) / name).string() + ": cannot stage the result: " + ec.message());
  }
  std::error_code ec;
  fs::remove_all(sibling, ec);
  ::close(siblingLock);
}

void OutputStaging::commitVersioned() {
  const fs::path out(target_), stage(stageDir_), current = out / kCurrent;
  const std::string setName = stage.filename().string();
  std::string previous = readSymlink(current);
  if (!previous.empty()) {
    // Files of the previous set that this run does not write stay part of the set.
    std::error_code ec;
    if (fs::is_directory(out / previous, ec)) carryOver(out / previous, stage, names_);
  } else {
    // First set in this layout: output names that are plain files hold the old set. They get a version folder of
    // their own first, so turning them into links below changes nothing a reader sees.
    std::vector<std::string> plain;
    for (const auto& name : names_) {
      struct stat st;
      if (::lstat((out / name).c_str(), &st) == 0 && S_ISREG(st.st_mode)) plain.push_back(name);
    }
    if (!plain.empty()) {
      const std::string oldSet = kSetPrefix + uniqueSuffix() + "-old";
      if (::mkdir((out / oldSet).c_str(), 0777) != 0)
        throw Error(outDir_ + ": cannot keep the old results: " + errnoText(errno));
      for (const auto& name : plain)
        if (::link((out / name).c_str(), (out / oldSet / name).c_str()) != 0) {
          std::error_code ec;
          fs::copy_file(out / name, out / oldSet / name, ec);
        }
      replaceWithSymlink(current, oldSet);
      previous = oldSet;
    }
  }
  for (const auto& name : names_) {
    const std::string link = std::string(kCurrent) + "/" + name;
    if (readSymlink(out / name) != link) replaceWithSymlink(out / name, link);
  }
  replaceWithSymlink(current, setName);  // the commit: one rename
  stageDir_.clear();                     // the new set stays (removeStage only unlocks it)
  std::error_code ec;
  if (!previous.empty() && previous != setName) fs::remove_all(out / previous, ec);
}

}  // namespace blendmap::core
