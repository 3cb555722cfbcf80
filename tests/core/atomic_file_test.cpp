// Atomic writes: an OutputStaging that is not committed (or whose writer throws) leaves nothing behind; a commit
// into an existing folder replaces its own files and keeps unrelated ones; writeFileAtomic never tears a file.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {
using blendmap::test::slurp;
using blendmap::test::spit;

namespace fs = std::filesystem;

// Everything in the folder, hidden entries included, recursively.
std::vector<std::string> everything(const fs::path& dir) {
  return test::listFiles(dir);
}

TEST(AtomicFile, UncommittedStagingLeavesNothing) {
  test::TempDir tmp("stage");
  const fs::path out = tmp.path() / "result";
  {
    OutputStaging s(out.string());
    s.write("labels.json", "{}");
    s.write("curves.csv", [](std::ostream& o) { o << "a,b\n1,2\n"; });
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(everything(tmp.path()).size(), 3u);  // the hidden staging folder and its two files
  }
  EXPECT_TRUE(everything(tmp.path()).empty()) << "left behind: " << everything(tmp.path()).front();
}

TEST(AtomicFile, ThrowingWriterLeavesNothing) {
  test::TempDir tmp("stagethrow");
  const fs::path out = tmp.path() / "result";
  fs::create_directory(out);
  spit(out / "labels.json", "old");
  try {
    OutputStaging s(out.string());
    s.write("report.json", "new report");
    s.write("labels.json", [](std::ostream& o) {
      o << "half a file";
      throw std::runtime_error("writer failed");
    });
    s.commit();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "writer failed");
  }
  // The output folder is exactly as it was, and no staging folder remains.
  EXPECT_EQ(everything(tmp.path()), (std::vector<std::string>{"result", "result/labels.json"}));
  EXPECT_EQ(slurp(out / "labels.json"), "old");
}

TEST(AtomicFile, CommitIntoExistingFolderKeepsUnrelatedFiles) {
  test::TempDir tmp("stagecommit");
  const fs::path out = tmp.path() / "result";
  fs::create_directories(out / "sub");
  spit(out / "notes.txt", "mine");
  spit(out / "sub" / "deep.txt", "also mine");
  spit(out / "labels.json", "old labels");
  {
    OutputStaging s(out.string());
    s.write("labels.json", "new labels");
    s.write("report.json", "report");
    s.commit();
    EXPECT_THROW(s.write("late.json", "x"), Error);
  }
  EXPECT_EQ(slurp(out / "notes.txt"), "mine");
  EXPECT_EQ(slurp(out / "sub" / "deep.txt"), "also mine");
  EXPECT_EQ(slurp(out / "labels.json"), "new labels");
  EXPECT_EQ(slurp(out / "report.json"), "report");
  EXPECT_EQ(everything(tmp.path()),
            (std::vector<std::string>{"result", "result/labels.json", "result/notes.txt", "result/report.json",
                                      "result/sub", "result/sub/deep.txt"}));
}

TEST(AtomicFile, CommitCreatesAFreshFolder) {
  test::TempDir tmp("stagefresh");
  const fs::path out = tmp.path() / "new";
  {
    OutputStaging s(out.string());
    s.write("a.txt", "A");
    s.write("b.bin", std::string("\0\1\2", 3));
    s.commit();
  }
  EXPECT_EQ(everything(tmp.path()), (std::vector<std::string>{"new", "new/a.txt", "new/b.bin"}));
  EXPECT_EQ(slurp(out / "b.bin"), std::string("\0\1\2", 3));
}

TEST(AtomicFile, BadOutputFoldersAreErrors) {
  test::TempDir tmp("stagebad");
  spit(tmp.path() / "file", "x");
  EXPECT_THROW(OutputStaging((tmp.path() / "file").string()), Error);
  EXPECT_THROW(OutputStaging((tmp.path() / "missing" / "deeper" / "out").string()), Error);
  EXPECT_THROW(OutputStaging(""), Error);
  EXPECT_EQ(everything(tmp.path()), (std::vector<std::string>{"file"}));
}

TEST(AtomicFile, WriteFileAtomicNeverTears) {
  test::TempDir tmp("atomic");
  const fs::path p = tmp.path() / "session.json";
  writeFileAtomic(p.string(), "first");
  EXPECT_EQ(slurp(p), "first");
  writeFileAtomic(p.string(), "second, longer");
  EXPECT_EQ(slurp(p), "second, longer");
  EXPECT_THROW(writeFileAtomic(p.string(),
                               [](std::ostream& o) {
                                 o << "partial";
                                 throw Error("disk on fire");
                               }),
               Error);
  EXPECT_EQ(slurp(p), "second, longer");
  EXPECT_EQ(everything(tmp.path()), (std::vector<std::string>{"session.json"}));
  EXPECT_THROW(writeFileAtomic((tmp.path() / "nope" / "x.json").string(), "x"), Error);
}

}  // namespace
}  // namespace blendmap::core
