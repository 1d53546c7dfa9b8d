// `cairn loops eval` and `cairn loops vocabulary` end to end: a synthetic room driven round
// once and a half (`cairn synth --loop-overlap`), and the shared real fr1/xyz frames, which hold no
// loop.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli_runner.h"
#include "common/test_data.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

class LoopsCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::TempDir("loops_cli"));
    std::ofstream(*dir_ / "room.json") << R"({"generator": {"seed": 1}, "texture_contrast": 0.3})";
    const test::RunResult synth =
        test::RunCairn("synth --out " + test::Quote((*dir_ / "loop").string()) + " --scene " +
                           test::Quote((*dir_ / "room.json").string()) +
                           " --trajectory loop --frames 300 --loop-overlap 0.3 --sensor kinect -q",
                       *dir_);
    ASSERT_EQ(synth.exit_code, 0) << synth.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* LoopsCli::dir_ = nullptr;

TEST_F(LoopsCli, FacesFindTheRevisitWithoutAFalseLoop) {
  const fs::path json = *dir_ / "faces.json", plot = *dir_ / "faces.svg";
  const test::RunResult r = test::RunCairn(
      "loops eval --tum " + test::Quote((*dir_ / "loop").string()) + " --mode orb --json " +
          test::Quote(json.string()) + " --plot " + test::Quote(plot.string()) + " -q",
      *dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = ReadJson(json);
  ASSERT_TRUE(j["has_ground_truth"].get<bool>());
  const nlohmann::json& faces = j["methods"]["faces"];
  const int positives = faces["queries_with_true_loop"];
  EXPECT_GE(positives, 4) << "a third of the lap again";
  EXPECT_EQ(faces["false_positives"], 0);
  EXPECT_GE(faces["recall"].get<double>(), 0.5);
  // Accepted loops within 2 cm and 1 degree of the true relative pose.
  EXPECT_LT(faces["loop_translation_error_m"].get<double>(), 0.02);
  EXPECT_LT(faces["loop_rotation_error_deg"].get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(plot));
}

TEST_F(LoopsCli, BagOfWordsNeedsAVocabularyAndRunsBesideTheFaces) {
  const test::RunResult missing = test::RunCairn(
      "loops eval --tum " + test::Quote((*dir_ / "loop").string()) + " --method bow -q", *dir_);
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.output, HasSubstr("--vocabulary"));
  // The vocabulary from another sequence: the default scene's traverse.
  const test::RunResult other = test::RunCairn(
      "synth --out " + test::Quote((*dir_ / "other").string()) + " --frames 40 --speed 60 -q",
      *dir_);
  ASSERT_EQ(other.exit_code, 0) << other.output;
  const fs::path vocabulary = *dir_ / "vocabulary.yml";
  const test::RunResult trained =
      test::RunCairn("loops vocabulary --tum " + test::Quote((*dir_ / "other").string()) +
                         " --mode orb -o " + test::Quote(vocabulary.string()) + " --words 100",
                     *dir_);
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  const fs::path json = *dir_ / "both.json";
  const test::RunResult r = test::RunCairn(
      "loops eval --tum " + test::Quote((*dir_ / "loop").string()) +
          " --mode orb --method faces,bow --vocabulary " + test::Quote(vocabulary.string()) +
          " --json " + test::Quote(json.string()) + " -q",
      *dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = ReadJson(json);
  ASSERT_TRUE(j["methods"].contains("faces"));
  ASSERT_TRUE(j["methods"].contains("bow"));
  EXPECT_EQ(j["methods"]["bow"]["keyframes"], j["methods"]["faces"]["keyframes"]);
  EXPECT_EQ(j["methods"]["bow"]["false_positives"], 0);
}

TEST_F(LoopsCli, WithoutGroundTruthTheLoopsAreListedButNotScored) {
  const fs::path copy = *dir_ / "no_truth";
  fs::copy(*dir_ / "loop", copy, fs::copy_options::recursive | fs::copy_options::skip_existing);
  fs::remove(copy / "groundtruth.txt");
  const test::RunResult r =
      test::RunCairn("loops eval --tum " + test::Quote(copy.string()) + " --mode orb", *dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cannot be scored"));
}

TEST(LoopsCliReal, NothingIsAcceptedOnFramesWithoutALoop) {
  CAIRN_REQUIRE_SHARED("rgbd/tum_fr1_xyz_first37/rgb.txt");
  const fs::path dir = test::TempDir("loops_cli_real");
  const fs::path json = dir / "xyz.json";
  const test::RunResult r = test::RunCairn(
      "loops eval --tum " + test::Quote(test::SharedFile("rgbd/tum_fr1_xyz_first37").string()) +
          " --json " + test::Quote(json.string()) + " -q",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["methods"]["faces"]["accepted"], 0);
  EXPECT_EQ(j["methods"]["faces"]["queries_with_true_loop"], 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cairn
