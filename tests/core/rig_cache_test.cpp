// The rig cache (core/formats/rig_cache.h): a hit gives exactly the rig loadRig parses, and every kind of damaged
// or stale entry is detected, not trusted, and rebuilt. The oracle is loadRig itself on the same files.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/formats/rig_cache.h"
#include "core/formats/rig_io.h"
#include "core/util/content_hash.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap {
namespace {

using core::RigCacheStatus;
using Outcome = RigCacheStatus::Outcome;

void expectSameRig(const core::Rig& a, const core::Rig& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.neutralName, b.neutralName);
  EXPECT_EQ(a.poseNames, b.poseNames);
  ASSERT_EQ(a.neutral.rows(), b.neutral.rows());
  EXPECT_TRUE((a.neutral.array() == b.neutral.array()).all());  // bit for bit, not approximately
  ASSERT_EQ(a.deltas.size(), b.deltas.size());
  for (size_t p = 0; p < a.deltas.size(); ++p) EXPECT_TRUE((a.deltas[p].array() == b.deltas[p].array()).all());
  EXPECT_EQ(a.faceOffsets, b.faceOffsets);
  EXPECT_EQ(a.faceIndices, b.faceIndices);
  EXPECT_EQ(a.meshDefects.refusedFaces, b.meshDefects.refusedFaces);
  EXPECT_EQ(a.meshDefects.degenerateFaces, b.meshDefects.degenerateFaces);
  EXPECT_EQ(a.weldedVertices, b.weldedVertices);
}

struct Fixture {
  test::TempDir dir{"blendmap-rigcache"};
  std::string rig = test::writeTinyRig(dir.str("rig"));
  core::RigCacheOptions cache{dir.str("cache"), ""};
};

core::Rig load(const Fixture& f, RigCacheStatus& st) {
  return core::loadRigCached(f.rig, {}, f.cache, &st);
}

TEST(RigCache, SecondLoadIsAHitEqualToParsing) {
  Fixture f;
  const core::Rig parsed = core::loadRig(f.rig);
  RigCacheStatus st;
  expectSameRig(load(f, st), parsed);
  EXPECT_EQ(st.outcome, Outcome::Miss);
  EXPECT_TRUE(st.written);
  EXPECT_TRUE(std::filesystem::is_regular_file(st.file)) << st.file;
  EXPECT_EQ(st.file.rfind(f.cache.dir, 0), 0u) << "the entry is in the cache folder given";
  expectSameRig(load(f, st), parsed);
  EXPECT_EQ(st.outcome, Outcome::Hit);
  // A copy of the rig elsewhere has the same content: the same entry serves it, with its own source.
  const std::string copy = f.dir.str("copy");
  std::filesystem::copy(f.rig, copy);
  const core::Rig fromCopy = core::loadRigCached(copy, {}, f.cache, &st);
  EXPECT_EQ(st.outcome, Outcome::Hit);
  expectSameRig(fromCopy, core::loadRig(copy));
}

TEST(RigCache, DamagedEntriesAreRebuiltNeverTrusted) {
  Fixture f;
  const core::Rig parsed = core::loadRig(f.rig);
  RigCacheStatus st;
  load(f, st);
  const std::string entry = st.file;
  const std::string good = test::slurp(entry);
  ASSERT_GT(good.size(), 100u);
  struct Damage {
    const char* what;
    std::string bytes;
    const char* reason;
  };
  std::string magic = good, version = good, key = good, payload = good, tail = good + "x";
  magic[0] = 'X';
  version[8] ^= 1;
  key[16] ^= 1;
  payload[good.size() / 2] ^= 0x40;  // one bit of some vertex coordinate
  // A payload whose hash is right but whose rig is not (a face index past the vertices, as a buggy writer might
  // make): the hash is recomputed so that only Rig::validate can catch it.
  std::string inconsistent = good;
  const size_t lastFaceIndex = good.size() - 12 - 4;  // the payload ends with faceIndices, then three int32
  const int32_t bad = 1 << 30;
  std::memcpy(inconsistent.data() + lastFaceIndex, &bad, 4);
  const uint64_t rehash = core::hashBytes(std::string_view(inconsistent).substr(40));  // the header is 40 bytes
  std::memcpy(inconsistent.data() + 32, &rehash, 8);
  const std::vector<Damage> damages = {
      {"empty", "", "truncated header"},
      {"truncated in the header", good.substr(0, 20), "truncated header"},
      {"truncated in the payload", good.substr(0, good.size() - 7), "truncated"},
      {"trailing bytes", tail, "trailing bytes"},
      {"wrong magic", magic, "wrong magic"},
      {"another version", version, "another format version"},
      {"another key", key, "key mismatch"},
      {"a flipped payload bit", payload, "payload hash mismatch"},
      {"a consistent hash over an inconsistent rig", inconsistent, ""},
  };
  for (const Damage& d : damages) {
    SCOPED_TRACE(d.what);
    test::spit(entry, d.bytes);
    expectSameRig(load(f, st), parsed);
    EXPECT_EQ(st.outcome, Outcome::Rebuilt);
    if (*d.reason)
      EXPECT_EQ(st.reason, d.reason);
    else
      EXPECT_EQ(st.reason.rfind("inconsistent: ", 0), 0u) << st.reason;
    EXPECT_EQ(test::slurp(entry), good) << "rebuilt entry is the original again";
    load(f, st);
    EXPECT_EQ(st.outcome, Outcome::Hit);
  }
}

TEST(RigCache, EditedRigFilesGetANewEntry) {
  Fixture f;
  RigCacheStatus st;
  load(f, st);
  const std::string first = st.file;
  // Move one vertex of one pose: the key changes, the stale entry is not used.
  const std::string pose = f.rig + "/" + core::loadRig(f.rig).poseNames[0] + ".obj";
  std::string text = test::slurp(pose);
  const size_t v = text.find("\nv ");
  ASSERT_NE(v, std::string::npos);
  const size_t end = text.find('\n', v + 1);
  std::istringstream line(text.substr(v + 3, end - v - 3));
  double x, y, z;
  ASSERT_TRUE(line >> x >> y >> z);
  text.replace(v + 1, end - v - 1, "v " + std::to_string(x + 0.25) + " " + std::to_string(y) + " " + std::to_string(z));
  test::spit(pose, text);
  const core::Rig edited = load(f, st);
  EXPECT_EQ(st.outcome, Outcome::Miss);
  EXPECT_NE(st.file, first);
  expectSameRig(edited, core::loadRig(f.rig));
  // A new pose file: another key again.
  std::filesystem::copy_file(pose, f.rig + "/extra_pose.obj");
  const core::Rig more = load(f, st);
  EXPECT_EQ(st.outcome, Outcome::Miss);
  EXPECT_EQ(more.numPoses(), edited.numPoses() + 1);
}

TEST(RigCache, DisabledOrUnwritableCacheStillLoads) {
  Fixture f;
  RigCacheStatus st;
  const core::Rig a = core::loadRigCached(f.rig, {}, core::RigCacheOptions{}, &st);
  EXPECT_EQ(st.outcome, Outcome::Disabled);
  expectSameRig(a, core::loadRig(f.rig));
  const std::string file = f.dir.write("not_a_folder", "x");
  const core::Rig b = core::loadRigCached(f.rig, {}, core::RigCacheOptions{file + "/cache", ""}, &st);
  EXPECT_FALSE(st.written);
  expectSameRig(b, core::loadRig(f.rig));
  // A broken rig is the rig's error, not the cache's.
  test::spit(f.rig + "/" + a.poseNames[1] + ".obj", "v 1 2 3\nf 1 1 1\n");
  EXPECT_NE(test::errorOf([&] { core::loadRigCached(f.rig, {}, f.cache); }).find(a.poseNames[1]), std::string::npos);
}

TEST(ContentHash, PiecesAndFieldsAndFiles) {
  core::ContentHash a, b, c;
  a.add("hello, ");
  a.add("world: a text longer than one 32-byte block of the hash");
  b.add("hello, world: a text longer than one 32-byte block of the hash");
  EXPECT_EQ(a.value(), b.value());
  c.add("hello, world: a text longer than one 32-byte block of the hasH");
  EXPECT_NE(a.value(), c.value());
  core::ContentHash f1, f2;
  f1.addField("ab"), f1.addField("c");
  f2.addField("a"), f2.addField("bc");
  EXPECT_NE(f1.value(), f2.value());
  test::TempDir dir;
  const std::string text(100000, 'q');
  core::ContentHash fromFile, fromText;
  fromFile.addFile(dir.write("f.txt", text));
  fromText.add(text);
  EXPECT_EQ(fromFile.value(), fromText.value());
  EXPECT_EQ(core::hashHex(0x0123456789abcdefull), "0123456789abcdef");
  EXPECT_NE(test::errorOf([&] { core::ContentHash().addFile(dir.str("missing")); }).find("missing"), std::string::npos);
}

}  // namespace
}  // namespace blendmap
