// The bag-of-words baseline: a vocabulary trained on clustered descriptors describes images by
// their words; the same image scores 1, images of other words score low; the file round-trips.
#include "cairn/loop_closure/bow_vocabulary.h"

#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

// Descriptors scattered around `centres` (each row a 16-d centre), `per_centre` each.
cv::Mat Around(const cv::Mat& centres, const std::vector<int>& which, int per_centre,
               std::mt19937& rng) {
  std::normal_distribution<float> noise(0.0F, 0.05F);
  cv::Mat out(static_cast<int>(which.size()) * per_centre, centres.cols, CV_32F);
  int row = 0;
  for (int c : which)
    for (int k = 0; k < per_centre; ++k, ++row)
      for (int j = 0; j < centres.cols; ++j)
        out.at<float>(row, j) = centres.at<float>(c, j) + noise(rng);
  return out;
}

TEST(BowVocabularyTest, SameWordsScoreHighOtherWordsLow) {
  std::mt19937 rng(5);
  cv::Mat centres(20, 16, CV_32F);
  cv::randu(centres, 0.0F, 10.0F);
  std::vector<cv::Mat> training;
  for (int image = 0; image < 10; ++image) {
    std::vector<int> which;
    for (int c = 0; c < 20; ++c)
      if ((c + image) % 3 != 0) which.push_back(c);
    training.push_back(Around(centres, which, 5, rng));
  }
  BowTrainingOptions options;
  options.words = 20;
  const BowVocabulary v = BowVocabulary::Train(training, options);
  EXPECT_EQ(v.Words(), 20);
  const cv::Mat a = v.Describe(Around(centres, {0, 1, 2, 3, 4, 5}, 4, rng));
  const cv::Mat a2 = v.Describe(Around(centres, {0, 1, 2, 3, 4, 5}, 4, rng));
  const cv::Mat b = v.Describe(Around(centres, {10, 11, 12, 13, 14, 15}, 4, rng));
  EXPECT_NEAR(cv::norm(a), 1.0, 1e-5);
  EXPECT_GT(BowVocabulary::Score(a, a2), 0.95);
  EXPECT_LT(BowVocabulary::Score(a, b), 0.05);
  EXPECT_DOUBLE_EQ(BowVocabulary::Score(a, b), BowVocabulary::Score(b, a));
  EXPECT_DOUBLE_EQ(cv::norm(v.Describe(cv::Mat())), 0.0);

  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "cairn_bow_vocabulary_test.yml";
  v.Save(file.string());
  const BowVocabulary loaded = BowVocabulary::Load(file.string());
  EXPECT_EQ(loaded.Words(), 20);
  EXPECT_NEAR(BowVocabulary::Score(loaded.Describe(Around(centres, {0, 1, 2, 3, 4, 5}, 4, rng)), a),
              1.0, 0.05);
  std::filesystem::remove(file);
}

TEST(BowVocabularyTest, BadInputIsAnErrorNamingWhatIsWrong) {
  EXPECT_THROW(BowVocabulary::Train({}), InputError);
  std::mt19937 rng(1);
  cv::Mat centres(4, 8, CV_32F);
  cv::randu(centres, 0.0F, 1.0F);
  BowTrainingOptions options;
  options.words = 4;
  const BowVocabulary v = BowVocabulary::Train({Around(centres, {0, 1, 2, 3}, 5, rng)}, options);
  EXPECT_THROW(v.Describe(cv::Mat(3, 5, CV_32F, cv::Scalar(0))), InputError);
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "cairn_bow_not_a_vocabulary.yml";
  std::ofstream(file) << "%YAML:1.0\n---\nwords: 3\n";
  try {
    BowVocabulary::Load(file.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
  EXPECT_THROW(BowVocabulary::Load("/nonexistent/vocabulary.yml"), InputError);
}

}  // namespace
}  // namespace cairn
