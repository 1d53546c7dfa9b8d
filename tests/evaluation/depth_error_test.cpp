#include "cairn/evaluation/depth_error.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cairn::evaluation {
namespace {

TEST(DepthErrorHistogram, StatisticsOfKnownErrors) {
  DepthErrorHistogram h;
  // 95 errors of 1 mm and 5 of -3 mm (signs do not matter).
  for (int i = 0; i < 95; ++i) h.Add(0.001);
  for (int i = 0; i < 5; ++i) h.Add(-0.003);
  EXPECT_EQ(h.count(), 100u);
  EXPECT_NEAR(h.RmsMm(), std::sqrt((95 * 1.0 + 5 * 9.0) / 100.0), 1e-9);
  EXPECT_NEAR(h.MeanMm(), (95 * 1.0 + 5 * 3.0) / 100.0, 1e-9);
  EXPECT_NEAR(h.MaxMm(), 3.0, 1e-9);
  // The quantiles fall in the 1 um bin of their error (reported at its centre).
  EXPECT_NEAR(h.PercentileMm(0.95), 1.0, 0.001);
  EXPECT_NEAR(h.PercentileMm(0.99), 3.0, 0.001);
  EXPECT_EQ(DepthErrorHistogram().PercentileMm(0.95), 0.0);
}

// A 2 x 3 frame: what counts as valid, as seen by both, and where the truth is missing.
TEST(DepthErrorEvaluator, CountsPixelsByVisibilityValidityAndTruth) {
  cv::Mat depth(2, 3, CV_32FC1, cv::Scalar(1.002f));
  cv::Mat truth(2, 3, CV_32FC1, cv::Scalar(1.0f));
  truth.at<float>(1, 2) = 0.0f;  // no true depth
  cv::Mat valid(2, 3, CV_8UC1, cv::Scalar(255));
  valid.at<unsigned char>(0, 0) = 0;  // decoder said invalid
  cv::Mat visible(2, 3, CV_8UC1, cv::Scalar(255));
  visible.at<unsigned char>(1, 1) = 0;  // projector shadow
  DepthErrorEvaluator e;
  e.AddFrame(depth, valid, truth, visible, true);
  EXPECT_EQ(e.frames(), 1u);
  EXPECT_EQ(e.both_visible_pixels(), 5u);
  EXPECT_NEAR(e.ValidFraction(), 4.0 / 5.0, 1e-12);  // (0,1) (0,2) (1,0) (1,2) of 5 seen
  EXPECT_EQ(e.errors().count(), 4u);                 // 5 valid, one without truth
  EXPECT_NEAR(e.errors().RmsMm(), 2.0, 1e-3);        // float 1.002 - 1.0

  nlohmann::ordered_json j;
  e.AppendJson(j);
  EXPECT_EQ(j["valid_pixels"], 5u);
  EXPECT_EQ(j["valid_outside_both_visible"], 1u);
  EXPECT_EQ(j["valid_without_ground_truth"], 1u);
  EXPECT_EQ(j["both_visible_source"], "projector_visible");
  e.AddFrame(depth, valid, truth, visible, false);
  nlohmann::ordered_json mixed;
  e.AppendJson(mixed);
  EXPECT_EQ(mixed["both_visible_source"], "mixed");
}

}  // namespace
}  // namespace cairn::evaluation
