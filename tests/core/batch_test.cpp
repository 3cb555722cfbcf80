// blendmap batch (issue 15), through the CLI: every take's outputs are those of a separate `blendmap retarget` run
// with the same options (byte for byte), finished takes are skipped on a rerun and redone when an input changes or
// with --force, a broken take fails alone, shards partition the takes and their merge is the single run's summary.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/util/json.h"
#include "core/util/text_file.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap {
namespace {

namespace fs = std::filesystem;
using test::runCli;

/// The CLI's stderr alone (stdout discarded), with environment assignments `env` ("A=1 B=2").
test::CommandResult cliStderr(const std::string& args, const std::string& env) {
  return test::runCommand("(" + env + " '" + test::cliPath() + "' " + args + " 2>&1 >/dev/null)");
}

/// summary.csv as rows of named cells (a plain split: the tests' errors have no commas in the cells compared).
std::vector<std::map<std::string, std::string>> readSummary(const std::string& path) {
  std::istringstream in(test::slurp(path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = core::splitFields(line, ',');
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f = core::splitFields(line, ',');
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < header.size() && c < f.size(); ++c) row[header[c]] = f[c];
    rows.push_back(row);
  }
  return rows;
}

std::map<std::string, std::string> byName(const std::vector<std::map<std::string, std::string>>& rows,
                                          const std::string& column) {
  std::map<std::string, std::string> out;
  for (const auto& r : rows) out[r.at("name")] = r.at(column);
  return out;
}

void expectSameOutputs(const std::string& a, const std::string& b) {
  for (const char* f : {"labels.csv", "curves.csv", "mesh.pc2"}) {
    const std::string x = test::slurp(fs::path(a) / f), y = test::slurp(fs::path(b) / f);
    EXPECT_FALSE(x.empty()) << a << "/" << f;
    EXPECT_TRUE(x == y) << f << " differs between " << a << " and " << b;
  }
  const core::Json ra = core::Json::parseFile(a + "/report.json"), rb = core::Json::parseFile(b + "/report.json");
  EXPECT_EQ(ra.find("metrics")->dump(), rb.find("metrics")->dump());
  EXPECT_EQ(ra.find("solver")->asString(), rb.find("solver")->asString());
}

struct TinyBatch {
  test::TempDir dir{"blendmap-batch"};
  std::string rig = test::writeTinyRig(dir.str("rig"));
  std::string cache = dir.str("cache");
  TinyBatch() {
    fs::create_directories(dir.str("takes"));
    test::writeTinyTake(dir.str("takes/a.csv"), 20);
    test::writeTinyTake(dir.str("takes/b.csv"), 30);
    test::writeTinyTake(dir.str("takes/c.csv"), 40);
    dir.write("takes/broken.csv", "frame,marker,x,y,z\n0,v17,1,2\n");
    // Per-row options: b by the independent solver, c with its own k_s and a flag.
    dir.write("takes.csv",
              "# take, output name and per-take options\n"
              "take,name,solver,ks,cold-start\n"
              "takes/a.csv,a,,,\n"
              "takes/b.csv,b_independent,independent,,\n"
              "takes/c.csv,c,,0.5,yes\n"
              "takes/broken.csv,broken,,,\n");
  }
  std::string batch(const std::string& out, const std::string& extra = "") const {
    return "batch --manifest " + dir.str("takes.csv") + " --rig " + rig + " --out " + out + " --rig-cache " + cache +
           " --kt 0.2 " + extra;
  }
};

TEST(BatchCli, SameOutputsAsSeparateRetargetRunsResumableAndABrokenTakeFailsAlone) {
  TinyBatch b;
  const std::string out = b.dir.str("out");
  auto r = runCli(b.batch(out));
  EXPECT_EQ(r.exitCode, 1) << "a take failed: the exit status says so\n" << r.output;
  std::set<std::string> top;
  for (const auto& e : fs::directory_iterator(out)) top.insert(e.path().filename().string());
  EXPECT_EQ(top, (std::set<std::string>{"a", "b_independent", "c", "summary.csv", "summary.md"}));
  // One rig load for the four takes.
  size_t loads = 0;
  for (size_t p = r.output.find("loaded rig"); p != std::string::npos; p = r.output.find("loaded rig", p + 1)) ++loads;
  EXPECT_EQ(loads, 1u) << r.output;
  auto rows = readSummary(out + "/summary.csv");
  ASSERT_EQ(rows.size(), 4u) << test::slurp(out + "/summary.csv");
  const auto status = byName(rows, "status");
  EXPECT_EQ(status.at("a"), "done");
  EXPECT_EQ(status.at("b_independent"), "done");
  EXPECT_EQ(status.at("c"), "done");
  EXPECT_EQ(status.at("broken"), "failed");
  EXPECT_NE(byName(rows, "error").at("broken").find("broken.csv"), std::string::npos) << "the error names the file";
  EXPECT_FALSE(fs::exists(out + "/broken")) << "no half-written output for the failed take";
  EXPECT_EQ(byName(rows, "frames").at("b_independent"), "30");
  EXPECT_EQ(byName(rows, "solver").at("b_independent"), "independent");
  EXPECT_NE(test::slurp(out + "/summary.md").find("| c | done |"), std::string::npos);

  // The oracle: separate `blendmap retarget` runs with the same options.
  const std::map<std::string, std::pair<std::string, std::string>> separate = {
      {"a", {"a.csv", ""}},
      {"b_independent", {"b.csv", "--solver independent"}},
      {"c", {"c.csv", "--ks 0.5 --cold-start"}}};
  for (const auto& [name, spec] : separate) {
    const std::string own = b.dir.str("single_" + name);
    auto s = runCli("retarget --no-rig-cache --rig " + b.rig + " --take " + b.dir.str("takes/" + spec.first) +
                    " --kt 0.2 " + spec.second + " --out " + own);
    ASSERT_EQ(s.exitCode, 0) << s.output;
    SCOPED_TRACE(name);
    expectSameOutputs(out + "/" + name, own);
    const core::Json report = core::Json::parseFile(out + "/" + name + "/report.json");
    ASSERT_NE(report.find("batch"), nullptr);
    EXPECT_EQ(report.find("batch")->find("input_hash")->asString().size(), 16u);
  }

  // A rerun skips the finished takes (their files untouched) and tries the broken one again.
  const auto before = fs::last_write_time(out + "/a/mesh.pc2");
  r = runCli(b.batch(out));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("loaded rig " + b.rig + " in "), std::string::npos) << "for the broken take\n" << r.output;
  EXPECT_NE(r.output.find("(from the rig cache)"), std::string::npos) << r.output;
  auto again = byName(readSummary(out + "/summary.csv"), "status");
  EXPECT_EQ(again.at("a"), "skipped");
  EXPECT_EQ(again.at("b_independent"), "skipped");
  EXPECT_EQ(again.at("c"), "skipped");
  EXPECT_EQ(again.at("broken"), "failed");
  EXPECT_EQ(fs::last_write_time(out + "/a/mesh.pc2"), before);
  EXPECT_EQ(byName(readSummary(out + "/summary.csv"), "marker_rms"), byName(rows, "marker_rms"))
      << "a skipped take's metrics come from its report";

  // A changed input (the take's contents; an option) redoes exactly the takes it concerns.
  test::writeTinyTake(b.dir.str("takes/a.csv"), 25);
  test::spit(b.dir.str("takes/broken.csv"), test::slurp(b.dir.str("takes/b.csv")));  // repaired
  r = runCli(b.batch(out));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  again = byName(readSummary(out + "/summary.csv"), "status");
  EXPECT_EQ(again.at("a"), "done");
  EXPECT_EQ(again.at("broken"), "done");
  EXPECT_EQ(again.at("c"), "skipped");
  EXPECT_EQ(byName(readSummary(out + "/summary.csv"), "frames").at("a"), "25");
  r = runCli(b.batch(out, "--threads 1 --max-memory 4"));  // options that do not change results
  EXPECT_EQ(r.exitCode, 0) << r.output;
  for (const auto& [name, s] : byName(readSummary(out + "/summary.csv"), "status")) EXPECT_EQ(s, "skipped") << name;
  r = runCli(b.batch(out, "--ks 0.3"));  // every take's options changed
  EXPECT_EQ(r.exitCode, 0) << r.output;
  again = byName(readSummary(out + "/summary.csv"), "status");
  EXPECT_EQ(again.at("b_independent"), "done");
  EXPECT_EQ(again.at("c"), "skipped") << "c's own ks column wins over the command line's, so its inputs are the same";
  r = runCli(b.batch(out, "--ks 0.3 --force --quiet"));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output, "") << "--quiet prints nothing";
  for (const auto& [name, s] : byName(readSummary(out + "/summary.csv"), "status")) EXPECT_EQ(s, "done") << name;
}

TEST(BatchCli, GlobShardsPartitionTheTakesAndMergeIsTheSingleRunsSummary) {
  TinyBatch b;
  const std::string pattern = "'" + b.dir.str("takes") + "/*.csv'";
  const std::string common = " --rig " + b.rig + " --rig-cache " + b.cache + " --quiet";
  auto r = runCli("batch --takes " + pattern + common + " --out " + b.dir.str("single"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  const std::string sharded = b.dir.str("sharded");
  std::set<std::string> seen;
  for (int i = 0; i < 3; ++i) {
    r = runCli("batch --takes " + pattern + common + " --out " + sharded + " --shard " + std::to_string(i) + "/3");
    EXPECT_TRUE(r.exitCode == 0 || r.exitCode == 1) << r.output;
    EXPECT_FALSE(fs::exists(sharded + "/summary.csv")) << "a shard leaves the summary to --merge";
    const core::Json rows = core::Json::parseFile(sharded + "/.batch/shard-" + std::to_string(i) + "-of-3.json");
    for (const core::Json& row : rows.asArray()) EXPECT_TRUE(seen.insert(row.find("name")->asString()).second);
    if (i == 1) {
      auto early = runCli("batch --merge " + sharded);
      EXPECT_EQ(early.exitCode, 1);
      EXPECT_NE(early.output.find("shards 2 of 3 have not finished"), std::string::npos) << early.output;
    }
  }
  EXPECT_EQ(seen, (std::set<std::string>{"a", "b", "broken", "c"})) << "every take in exactly one shard";
  r = runCli("batch --merge " + sharded);
  EXPECT_EQ(r.exitCode, 1) << "the broken take failed in its shard\n" << r.output;
  auto single = readSummary(b.dir.str("single/summary.csv")), merged = readSummary(sharded + "/summary.csv");
  ASSERT_EQ(single.size(), merged.size());
  for (size_t i = 0; i < single.size(); ++i)
    for (const auto& [column, value] : single[i])
      if (column != "seconds" && column != "retarget_seconds") {
        EXPECT_EQ(merged[i].at(column), value) << column;
      }
  for (const char* take : {"a", "b", "c"}) expectSameOutputs(b.dir.str("single/") + take, sharded + "/" + take);
}

TEST(BatchCli, RigsPerRowLoadOnceEachAndAMissingRigOrMapFailsOnlyItsTakes) {
  TinyBatch b;
  const std::string other = b.dir.str("other_rig");
  fs::copy(b.rig, other);
  b.dir.write("rigs.csv",
              "take,name,rig,map\n"
              "takes/a.csv,a1,rig,\n"
              "takes/b.csv,b2,other_rig,\n"
              "takes/c.csv,c1,rig,\n"
              "takes/a.csv,lost,no_such_rig,\n"
              "takes/b.csv,lost2,no_such_rig,\n"
              "takes/c.csv,nomap,rig,no_such_map.csv\n");
  const std::string out = b.dir.str("out");
  auto r = runCli("batch --manifest " + b.dir.str("rigs.csv") + " --rig-cache " + b.cache + " --out " + out);
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("loaded rig " + b.rig + " in"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("loaded rig " + other + " in"), std::string::npos) << r.output;
  size_t loads = 0;
  for (size_t p = r.output.find("loaded rig"); p != std::string::npos; p = r.output.find("loaded rig", p + 1)) ++loads;
  EXPECT_EQ(loads, 2u) << "one load per rig, the takes grouped by rig\n" << r.output;
  EXPECT_NE(r.output.find("(from the rig cache)"), std::string::npos) << "the copy has the same content\n" << r.output;
  const auto rows = readSummary(out + "/summary.csv");
  const auto status = byName(rows, "status"), error = byName(rows, "error");
  for (const char* ok : {"a1", "b2", "c1"}) EXPECT_EQ(status.at(ok), "done") << ok;
  for (const char* lost : {"lost", "lost2"}) {
    EXPECT_EQ(status.at(lost), "failed");
    EXPECT_NE(error.at(lost).find("no_such_rig: rig not found"), std::string::npos) << error.at(lost);
  }
  EXPECT_EQ(status.at("nomap"), "failed");
  EXPECT_NE(error.at("nomap").find("no_such_map.csv: marker map not found"), std::string::npos) << error.at("nomap");
  // Takes a and c differ, and so do their outputs: the byte comparisons of the other tests can fail.
  EXPECT_NE(test::slurp(out + "/a1/mesh.pc2"), test::slurp(out + "/c1/mesh.pc2"));
}

TEST(BatchCli, BadManifestsAndOptionsFailBeforeAnyWork) {
  TinyBatch b;
  const std::string out = b.dir.str("out");
  auto expectError = [&](const std::string& manifest, int code, const std::string& words) {
    SCOPED_TRACE(manifest);
    b.dir.write("bad.csv", manifest);
    auto r = runCli("batch --manifest " + b.dir.str("bad.csv") + " --rig " + b.rig + " --out " + out);
    EXPECT_EQ(r.exitCode, code) << r.output;
    EXPECT_NE(r.output.find(words), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  };
  expectError("take,speed\ntakes/a.csv,3\n", 1, "line 1: column 'speed' is neither");
  expectError("name,map\nx,y\n", 1, "needs a 'take' column");
  expectError("take,name\ntakes/a.csv,x\ntakes/b.csv,x\n", 1, "output name 'x' is also");
  expectError("take,name\ntakes/a.csv,../up\n", 1, "output name '../up' must be");
  expectError("take,ks\ntakes/a.csv,-3\n", 2, "line 2: ");
  expectError("take,refit\ntakes/a.csv,maybe\n", 1, "is a flag");
  expectError("take,ks\ntakes/a.csv\n", 1, "has 1 fields but the header has 2");
  auto r = runCli("batch --takes " + b.dir.str("takes") + " --rig " + b.rig + " --out " + out + " --shard 3/3");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("0 <= I < N"), std::string::npos) << r.output;
  r = runCli("batch --takes " + b.dir.str("takes") + " --rig " + b.rig + " --out " + out + " --kss 2");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  r = runCli("batch --takes '" + b.dir.str("takes") + "/*.trc' --rig " + b.rig + " --out " + out);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("no take files match"), std::string::npos) << r.output;
  r = runCli("batch --merge " + b.dir.str("nothing"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("no shard results"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(BatchCli, ProgressIsABarOnATerminalPlainLinesElsewhereAndNothingWhenQuiet) {
  TinyBatch b;
  const std::string take = b.dir.str("takes/c.csv");
  const std::string retarget = "retarget --rig " + b.rig + " --take " + take + " --rig-cache " + b.cache + " --out ";
  auto plain = cliStderr(retarget + b.dir.str("o1"), "BLENDMAP_PROGRESS=plain BLENDMAP_PROGRESS_INTERVAL=0");
  EXPECT_EQ(plain.exitCode, 0) << plain.output;
  EXPECT_NE(plain.output.find("% solving, "), std::string::npos) << plain.output;
  EXPECT_NE(plain.output.find("retarget: 100% done, "), std::string::npos) << plain.output;
  EXPECT_NE(plain.output.find("elapsed, about"), std::string::npos) << plain.output;
  EXPECT_NE(plain.output.find("%/s"), std::string::npos) << plain.output;
  EXPECT_EQ(plain.output.find('\r'), std::string::npos) << "no carriage returns in a log";
  auto bar = cliStderr(retarget + b.dir.str("o2"), "BLENDMAP_PROGRESS=bar");
  EXPECT_NE(bar.output.find("\rretarget [####"), std::string::npos) << bar.output;
  EXPECT_NE(bar.output.find(" left"), std::string::npos) << bar.output;
  auto quiet = test::runCommand("BLENDMAP_PROGRESS=bar BLENDMAP_PROGRESS_INTERVAL=0 '" + test::cliPath() + "' " +
                                retarget + b.dir.str("o3") + " --quiet");
  EXPECT_EQ(quiet.exitCode, 0);
  EXPECT_EQ(quiet.output, "");
  auto unset = cliStderr(retarget + b.dir.str("o4"), "BLENDMAP_PROGRESS=plain");
  EXPECT_EQ(unset.output, "") << "a run shorter than the 5 s interval prints no progress lines in a log";
  auto batch = cliStderr(b.batch(b.dir.str("o5")), "BLENDMAP_PROGRESS=plain BLENDMAP_PROGRESS_INTERVAL=0");
  EXPECT_NE(batch.output.find("batch:  75% c hashing inputs"), std::string::npos) << "c is the 4th of 4 (by name)\n"
                                                                                  << batch.output;
  EXPECT_TRUE(batch.output.find(" takes/s, ") != std::string::npos ||
              batch.output.find(" takes/min, ") != std::string::npos)
      << batch.output;
  const std::string exportCmd = "export --from " + b.dir.str("o1") + " --rig " + b.rig + " --rig-cache " + b.cache +
                                " --format mdd --out " + b.dir.str("r.mdd");
  b.dir.write("variants.txt",
              "bp ; bp k=0.1 ; 0.1 ; --solver bp --ks 0.1\nindependent ; independent ; 0 ; --solver independent\n");
  auto eval = cliStderr("eval --rig " + b.rig + " --rig-cache " + b.cache + " --take " + take + " --variants " +
                            b.dir.str("variants.txt") + " --no-figures --out " + b.dir.str("eval"),
                        "BLENDMAP_PROGRESS=plain BLENDMAP_PROGRESS_INTERVAL=0");
  EXPECT_EQ(eval.exitCode, 0) << eval.output;
  EXPECT_NE(eval.output.find("eval:  50% take independent, "), std::string::npos) << eval.output;
  EXPECT_NE(eval.output.find(" runs/"), std::string::npos) << eval.output;
  auto exp = cliStderr(exportCmd, "BLENDMAP_PROGRESS=plain BLENDMAP_PROGRESS_INTERVAL=0");
  EXPECT_EQ(exp.exitCode, 0) << exp.output;
  EXPECT_NE(exp.output.find("export:  60% writing mdd"), std::string::npos) << exp.output;
}

}  // namespace
}  // namespace blendmap
