// Outputs commit as a set (issue 10): a reader of the output folder sees all the old files or all the new ones,
// also when a commit cannot complete, when runs are killed (their staging folders are removed by the next run) and
// when the output folder is a mount point (a versioned folder inside it and one symlink that is swapped). Also the
// commands that write outside OutputStaging: eval on a folder it cannot write, eval whose every variant failed,
// fit-map asked to write its overlay over its map.

#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {
using blendmap::test::slurp;
using blendmap::test::spit;

namespace fs = std::filesystem;
using test::TempDir;

void commitSet(const fs::path& out, const std::string& version, const std::vector<std::string>& names) {
  OutputStaging s(out.string());
  for (const auto& n : names) s.write(n, version);
  s.commit();
}

bool contains(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

TEST(OutputCommit, ACommitThatCannotCompleteLeavesEveryOldFile) {
  TempDir tmp("commit");
  const fs::path out = tmp.path() / "result";
  commitSet(out, "old", {"labels.csv", "curves.csv"});
  // report.json is a folder holding a user's file: no result file may replace it.
  fs::create_directory(out / "report.json");
  spit(out / "report.json" / "mine.txt", "mine");
  std::string msg;
  try {
    OutputStaging s(out.string());
    s.write("labels.csv", "new");
    s.write("curves.csv", "new");
    s.write("report.json", "new");
    s.commit();
  } catch (const Error& e) {
    msg = e.what();
  }
  EXPECT_TRUE(contains(msg, "report.json")) << msg;
  // All old: neither labels nor curves were replaced, the folder and its file are there.
  EXPECT_EQ(slurp(out / "labels.csv"), "old");
  EXPECT_EQ(slurp(out / "curves.csv"), "old");
  EXPECT_EQ(slurp(out / "report.json" / "mine.txt"), "mine");
  EXPECT_EQ(test::listFiles(tmp.path()).size(), 5u);  // result, its three entries and mine.txt: no staging left
}

TEST(OutputCommit, AReaderNeverSeesTwoSetsMixed) {
  TempDir tmp("commit");
  const fs::path out = tmp.path() / "result";
  const std::vector<std::string> names = {"labels.csv", "curves.csv", "mesh.pc2", "report.json"};
  commitSet(out, "0", names);
  spit(out / "notes.txt", "mine");
  std::atomic<bool> done{false};
  std::atomic<int> samples{0}, mixed{0};
  std::string example;
  std::thread reader([&] {
    while (!done) {
      // One snapshot: the folder as it is at one instant, its files read through that folder.
      const int dir = ::open(out.c_str(), O_RDONLY | O_DIRECTORY);
      if (dir < 0) continue;
      std::vector<std::string> seen;
      for (const auto& n : names) {
        const int fd = ::openat(dir, n.c_str(), O_RDONLY);
        if (fd < 0) break;  // the folder was replaced and removed meanwhile: no snapshot, not a mix
        char buf[16];
        const ssize_t k = ::read(fd, buf, sizeof buf);
        ::close(fd);
        seen.emplace_back(buf, k > 0 ? static_cast<size_t>(k) : 0);
      }
      ::close(dir);
      if (seen.size() != names.size()) continue;
      ++samples;
      for (const auto& v : seen)
        if (v != seen[0]) {
          if (mixed++ == 0) example = seen[0] + " / " + v;
          break;
        }
    }
  });
  for (int k = 1; k <= 300; ++k) commitSet(out, std::to_string(k), names);
  done = true;
  reader.join();
  EXPECT_GT(samples.load(), 0);
  EXPECT_EQ(mixed.load(), 0) << "a reader saw files of two runs at once, e.g. " << example;
  EXPECT_EQ(slurp(out / "labels.csv"), "300");
  EXPECT_EQ(slurp(out / "notes.txt"), "mine");  // carried over by every commit
}

TEST(OutputCommit, StagingFoldersOfKilledRunsAreRemovedByTheNextRun) {
  TempDir tmp("commit");
  const fs::path out = tmp.path() / "result";
  commitSet(out, "old", {"labels.csv"});
  // A run killed while writing: its staging folder stays behind, unlocked once the process is gone.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    OutputStaging s(out.string());
    s.write("labels.csv", std::string(1 << 20, 'x'));
    ::raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  // And one of an older naming (the aside folder of a non-exchanging commit).
  fs::create_directory(tmp.path() / ".result.staging-1-0.old");
  spit(tmp.path() / ".result.staging-1-0.old" / "labels.csv", "stale");
  int stale = 0;
  for (const auto& e : fs::directory_iterator(tmp.path())) stale += e.path().filename().string() != "result";
  ASSERT_EQ(stale, 2);
  {
    // A live run's staging folder is locked and must survive the next run's cleanup.
    OutputStaging live(out.string());
    live.write("labels.csv", "live");
    OutputStaging next(out.string());
    EXPECT_TRUE(fs::exists(live.stageDir())) << live.stageDir();
    next.write("labels.csv", "new");
    next.commit();
    live.commit();
  }
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(tmp.path())) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"result"});
  EXPECT_EQ(slurp(out / "labels.csv"), "live");
}

TEST(OutputCommit, ASymlinkToTheOutputFolderStaysASymlink) {
  TempDir tmp("commit");
  fs::create_directory(tmp.path() / "real");
  fs::create_directory_symlink("real", tmp.path() / "link");
  commitSet(tmp.path() / "link", "1", {"labels.csv"});
  EXPECT_TRUE(fs::is_symlink(tmp.path() / "link"));
  EXPECT_EQ(slurp(tmp.path() / "real" / "labels.csv"), "1");
}

// Runs `body` in a child process with its own mount namespace (private mounts: nothing leaks to the host) and
// returns its exit code; 77 when the namespace or the mount is not allowed (the test then skips).
int inMountNamespace(const std::function<int()>& body) {
  const pid_t child = ::fork();
  if (child < 0) return -1;
  if (child == 0) {
    if (::unshare(CLONE_NEWNS) != 0 || ::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) ::_exit(77);
    int code = 1;
    try {
      code = body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
    }
    ::_exit(code);
  }
  int status = 0;
  if (::waitpid(child, &status, 0) != child || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

#define CHILD_EXPECT(cond)                                \
  do {                                                    \
    if (!(cond)) {                                        \
      std::fprintf(stderr, "child: failed: %s\n", #cond); \
      return 1;                                           \
    }                                                     \
  } while (0)

TEST(OutputCommit, AMountPointCommitsAsASetThroughAVersionLink) {
  TempDir tmp("commit");
  const fs::path out = tmp.path() / "volume";
  fs::create_directory(out);
  const int code = inMountNamespace([&]() -> int {
    if (::mount("none", out.c_str(), "tmpfs", 0, nullptr) != 0) return 77;
    spit(out / "labels.csv", "0");  // a plain file from an earlier run
    spit(out / "notes.txt", "mine");
    commitSet(out, "1", {"labels.csv", "report.json"});
    CHILD_EXPECT(slurp(out / "labels.csv") == "1" && slurp(out / "report.json") == "1");
    CHILD_EXPECT(fs::is_symlink(out / ".blendmap-current") && fs::is_symlink(out / "labels.csv"));
    commitSet(out, "2", {"labels.csv", "report.json"});
    commitSet(out, "3", {"curves.csv"});  // a set that writes fewer files keeps the others of the last set
    CHILD_EXPECT(slurp(out / "labels.csv") == "2" && slurp(out / "curves.csv") == "3");
    CHILD_EXPECT(slurp(out / "notes.txt") == "mine");
    // A killed run's version folder goes; exactly the current version stays.
    fs::create_directory(out / ".blendmap-set-1-0");
    commitSet(out, "4", {"labels.csv"});
    int sets = 0;
    for (const auto& e : fs::directory_iterator(out))
      sets += e.path().filename().string().rfind(".blendmap-set-", 0) == 0;
    CHILD_EXPECT(sets == 1);
    CHILD_EXPECT(slurp(out / "labels.csv") == "4" && slurp(out / "report.json") == "2");
    // A failed set changes nothing.
    {
      OutputStaging s(out.string());
      s.write("labels.csv", "never");
    }
    CHILD_EXPECT(slurp(out / "labels.csv") == "4");
    return 0;
  });
  if (code == 77) GTEST_SKIP() << "mount namespaces are not available here";
  EXPECT_EQ(code, 0) << "see the child's messages above";
}

TEST(OutputCommit, PrepareOutputFolderNamesAReadOnlyFolder) {
  TempDir tmp("commit");
  const fs::path ro = tmp.path() / "ro";
  fs::create_directory(ro);
  const int code = inMountNamespace([&]() -> int {
    if (::mount("none", ro.c_str(), "tmpfs", MS_RDONLY, nullptr) != 0) return 77;
    const std::string inside = test::errorOf([&] { prepareOutputFolder((ro / "out").string()); });
    CHILD_EXPECT(contains(inside, (ro / "out").string() + ": cannot create the output folder"));
    CHILD_EXPECT(contains(inside, "Read-only file system"));
    const std::string itself = test::errorOf([&] { prepareOutputFolder(ro.string()); });
    CHILD_EXPECT(contains(itself, ro.string() + ": cannot write in the output folder"));
    return 0;
  });
  if (code == 77) GTEST_SKIP() << "mount namespaces are not available here";
  EXPECT_EQ(code, 0) << "see the child's messages above";
}

class CommandOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    rig = test::writeTinyRig(dir.str("rig"));
    take = test::writeTinyTake(dir.str("take.csv"), 8);
  }
  TempDir dir{"commit-cli"};
  std::string rig, take;
};

TEST_F(CommandOutputs, EvalOnAFolderItCannotCreateIsAClearError) {
  spit(dir.path() / "file", "x");
  const auto r =
      test::runCli("eval --rig '" + rig + "' --take '" + take + "' --no-figures --out '" + dir.str("file/out") + "'");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, dir.str("file/out") + ": cannot create the output folder")) << r.output;
  EXPECT_FALSE(contains(r.output, "internal error")) << r.output;
}

TEST_F(CommandOutputs, EvalOnAReadOnlyFolderIsAClearError) {
  const std::string ro = dir.str("ro");
  fs::create_directory(ro);
  const auto probe = test::runCommand("unshare -rm true");
  if (probe.exitCode != 0) GTEST_SKIP() << "unshare is not available: " << probe.output;
  const auto r = test::runCommand("unshare -rm sh -c \"mount -t tmpfs -o ro none '" + ro + "' && '" + test::cliPath() +
                                  "' eval --rig '" + rig + "' --take '" + take + "' --no-figures --out '" + ro + "'\"");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, ro + ": cannot write in the output folder")) << r.output;
  EXPECT_FALSE(contains(r.output, "internal error")) << r.output;
}

TEST_F(CommandOutputs, EvalFailsWhenEveryVariantFailed) {
  spit(dir.path() / "variants.txt", "bp ; bp bad ; 0 ; --ks -1\nglobal ; global bad ; 0 ; --solver nonsense\n");
  auto r = test::runCli("eval --rig '" + rig + "' --take '" + take + "' --no-figures --variants '" +
                        dir.str("variants.txt") + "' --out '" + dir.str("out") + "'");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "every variant failed")) << r.output;
  // One variant that works is enough for success (the failed one is reported in the table).
  spit(dir.path() / "variants.txt",
       "bp ; bp bad ; 0 ; --ks -1\nindependent ; independent ; 0 ; --solver independent\n");
  r = test::runCli("eval --rig '" + rig + "' --take '" + take + "' --no-figures --variants '" +
                   dir.str("variants.txt") + "' --out '" + dir.str("out2") + "'");
  EXPECT_EQ(r.exitCode, 0) << r.output;
}

TEST_F(CommandOutputs, FitMapRefusesAnOverlayOverItsMap) {
  const std::string landmarks = dir.write("landmarks.csv", "marker,vertex\nv17,17\nv20,20\nv65,65\n");
  const std::string base = "fit-map --rig '" + rig + "' --take '" + take + "' --landmarks '" + landmarks + "' --quiet ";
  auto r = test::runCli(base + "--out '" + dir.str("map.csv") + "' --overlay '" + dir.str("./map.csv") + "'");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "--overlay")) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "map.csv"));
  r = test::runCli(base + "--out '" + dir.str("map.csv") + "' --overlay '" + dir.str("map.png") + "'");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(slurp(dir.path() / "map.csv").rfind("# made by blendmap fit-map", 0), 0u);
}

}  // namespace
}  // namespace blendmap::core
