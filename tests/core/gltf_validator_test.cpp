// Every .glb we write passes Khronos' glTF-Validator (issue 12): the npm package gltf-validator, installed from the
// npm registry into a temporary folder when the test runs and run with node. Skips with a message when node or npm
// is missing (scripts/install-deps.sh installs them) or the registry cannot be reached.

#include <gtest/gtest.h>

#include "core/util/json.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap {
namespace {

using test::runCli;
using test::runCommand;

class GltfValidator : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (runCommand("command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1").exitCode != 0) {
      skip = "node and npm are not installed (scripts/install-deps.sh installs them)";
      return;
    }
    dir = new test::TempDir("blendmap-gltf-validator");
    const auto r = runCommand(
        "cd '" + dir->str() +
        "' && npm install --no-audit --no-fund --no-save --loglevel=error gltf-validator@2.0.0-dev.3.10 2>&1");
    if (r.exitCode != 0) skip = "npm could not install gltf-validator from the registry:\n" + r.output;
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  void SetUp() override {
    if (!skip.empty()) GTEST_SKIP() << skip;
  }
  // The validator's report on `glb`.
  static core::Json validate(const std::string& glb) {
    const auto r = runCommand("node '" + test::sourceDir() + "/tests/support/gltf_validator/validate.js' '" +
                              dir->str("node_modules") + "' '" + glb + "' 2>&1");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return core::Json::parse(r.output, "gltf-validator's report");
  }
  // Retargets the tiny take (`frames` frames) in `work` with --export glb and returns the .glb's path.
  static std::string exportGlb(const test::TempDir& work, int frames) {
    const std::string rig = test::writeTinyRig(work.str("rig"));
    const std::string take = test::writeTinyTake(work.str("take.csv"), frames);
    auto r = runCli("retarget --rig '" + rig + "' --take '" + take + "' --export glb --rig-unit cm --out '" +
                    work.str("out") + "' --quiet");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return work.str("out/result.glb");
  }
  static inline test::TempDir* dir = nullptr;
  static inline std::string skip;
};

TEST_F(GltfValidator, OurGlbExportHasNoErrors) {
  test::TempDir work("blendmap-gltf-valid");
  const core::Json report = validate(exportGlb(work, 30));
  std::string messages;
  for (const auto& m : report.find("messages")->asArray()) messages += m.asString() + "\n";
  EXPECT_EQ(report.find("numErrors")->asNumber(), 0) << messages;
  RecordProperty("warnings", static_cast<int>(report.find("numWarnings")->asNumber()));
  std::cout << "gltf-validator " << report.find("validatorVersion")->asString() << ": "
            << report.find("numErrors")->asNumber() << " errors, " << report.find("numWarnings")->asNumber()
            << " warnings\n"
            << messages;
}

TEST_F(GltfValidator, SplitShapesHaveNoErrors) {
  // Split shapes are sparse accessors (no buffer view of their own, indices and values views): the validator checks
  // the indices increase, the bounds cover the implicit zeros and the views carry no target.
  test::TempDir work("blendmap-gltf-split");
  exportGlb(work, 20);
  for (const char* split : {"features", "regions:3"}) {
    const std::string glb = work.str(std::string("split-") + split[0] + ".glb");
    const auto r = runCli("export --from '" + work.str("out") + "' --rig '" + work.str("rig") +
                          "' --format glb --rig-unit cm --split " + split + " --out '" + glb + "' --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const core::Json report = validate(glb);
    std::string messages;
    for (const auto& m : report.find("messages")->asArray()) messages += m.asString() + "\n";
    EXPECT_EQ(report.find("numErrors")->asNumber(), 0) << split << "\n" << messages;
  }
}

TEST_F(GltfValidator, TheValidatorCatchesABrokenFile) {
  // The oracle is only as good as its ability to fail: a .glb with a component type glTF does not have (5126, FLOAT,
  // made 5127; same length, so the container stays well formed) must not pass.
  test::TempDir work("blendmap-gltf-broken");
  std::string bytes = test::slurp(exportGlb(work, 10));
  const size_t at = bytes.find("5126");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 3] = '7';
  test::spit(work.str("broken.glb"), bytes);
  EXPECT_GT(validate(work.str("broken.glb")).find("numErrors")->asNumber(), 0);
}

}  // namespace
}  // namespace blendmap
