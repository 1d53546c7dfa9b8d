#include "cairn/frontend/tof_accuracy.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

TEST(TofAccuracy, LangeModelShape) {
  TofAccuracyModel m;  // indoor: no background, offset = amplitude
  // sigma = k * sqrt(A) / A = k / sqrt(A): four times the amplitude halves the noise.
  EXPECT_NEAR(TofRangeSigma(100.0, m), m.k / 10.0, 1e-12);
  EXPECT_NEAR(TofRangeSigma(400.0, m) / TofRangeSigma(100.0, m), 0.5, 1e-12);
  // Received amplitude ~ 1/d^2 indoors -> sigma grows linearly with distance (seed Eq. (8)).
  const double a1 = 1.0e4;  // amplitude at 1 m
  const double s1 = TofRangeSigma(a1, m);
  const double s3 = TofRangeSigma(a1 / 9.0, m);  // same surface at 3 m
  EXPECT_NEAR(s3 / s1, 3.0, 1e-9);
  // Background light adds shot noise.
  TofAccuracyModel lamp = m;
  lamp.background = 3.0 * 100.0;
  EXPECT_NEAR(TofRangeSigma(100.0, lamp), 2.0 * TofRangeSigma(100.0, m), 1e-12);
  EXPECT_TRUE(std::isinf(TofRangeSigma(0.0, m)));
  EXPECT_TRUE(std::isinf(TofRangeSigma(std::nan(""), m)));
}

TEST(TofAccuracy, FromSensorUsesTheNonAmbiguityRange) {
  const TofAccuracyModel m = TofAccuracyModel::FromSensor(20e6, 1.0);
  EXPECT_NEAR(m.k, 299792458.0 / 40e6 / (2.0 * std::sqrt(8.0)), 1e-12);
  EXPECT_NEAR(TofAccuracyModel().k, m.k, 1e-9);
  EXPECT_NEAR(TofAccuracyModel::FromSensor(20e6, 4.0).k, m.k / 2.0, 1e-12);
  EXPECT_THROW(TofAccuracyModel::FromSensor(0.0, 1.0), InputError);
  EXPECT_THROW(TofAccuracyModel::FromSensor(20e6, -1.0), InputError);
  TofAccuracyModel bad;
  bad.k = 0.0;
  EXPECT_THROW(TofRangeSigma(1.0, bad), InputError);
}

TEST(TofAccuracy, InverseAmplitudeLimit) {
  const TofAccuracyModel m = TofAccuracyModel::InverseAmplitude(0.01, 1000.0);
  EXPECT_NEAR(TofRangeSigma(1000.0, m), 0.01, 1e-15);
  EXPECT_NEAR(TofRangeSigma(250.0, m), 0.04, 1e-15);
  EXPECT_THROW(TofAccuracyModel::InverseAmplitude(0.0, 1000.0), InputError);
}

Frame MakeFrame(int w, int h) {
  Frame f;
  f.camera.width = w;
  f.camera.height = h;
  f.camera.fx = f.camera.fy = 100.0;
  f.camera.cx = (w - 1) / 2.0;
  f.camera.cy = (h - 1) / 2.0;
  f.depth = cv::Mat(h, w, CV_32FC1, cv::Scalar(2.0));
  f.source = "synthetic/tof/0001";
  return f;
}

TEST(TofAccuracy, FilterThresholdGrowsLinearlyWithDistance) {
  Frame f = MakeFrame(3, 1);
  TofAccuracyModel m;
  m.k = 1.0;  // sigma = 1 / sqrt(A)
  TofThreshold t;
  t.a = 0.01;
  t.b = 0.01;
  // Centre pixel: range = z. Pixel at depth 1 m: threshold 0.02 -> needs A >= 2500;
  // pixel at 4 m: threshold 0.05 -> needs A >= 400.
  f.depth.at<float>(0, 0) = 1.0f;
  f.depth.at<float>(0, 1) = 4.0f;
  f.depth.at<float>(0, 2) = 0.0f;  // no data stays invalid
  f.camera.cx = 1.0;
  f.camera.fx = 1e9;  // rays ~ parallel: range == depth
  f.amplitude = cv::Mat(1, 3, CV_32FC1, cv::Scalar(1000.0f));
  TofFilterStats s = ApplyTofAccuracyFilter(f, m, t);
  EXPECT_EQ(s.candidates, 2u);
  EXPECT_EQ(s.kept, 1u);
  EXPECT_EQ(f.valid.at<std::uint8_t>(0, 0), 0);    // 1 m: sigma 31.6 mm > 20 mm
  EXPECT_EQ(f.valid.at<std::uint8_t>(0, 1), 255);  // 4 m: sigma 31.6 mm <= 50 mm
  EXPECT_EQ(f.valid.at<std::uint8_t>(0, 2), 0);
  // A fixed threshold (b = 0) keeps neither.
  f.valid.release();
  t.b = 0.0;
  s = ApplyTofAccuracyFilter(f, m, t);
  EXPECT_EQ(s.kept, 0u);
  // The filter never re-validates a pixel an earlier mask rejected.
  f.valid = cv::Mat(1, 3, CV_8UC1, cv::Scalar(0));
  f.amplitude.setTo(1.0e6f);
  s = ApplyTofAccuracyFilter(f, m, t);
  EXPECT_EQ(s.candidates, 0u);
  EXPECT_EQ(s.kept, 0u);
}

TEST(TofAccuracy, FilterUsesRadialRange) {
  Frame f = MakeFrame(101, 1);
  TofAccuracyModel m;
  m.k = 1.0;
  TofThreshold t{0.0, 0.01};
  // Pixel u = 100 lies 50 px = 0.5 rad-tan off axis: range = z * sqrt(1.25).
  const double z = 2.0;
  const double range = z * std::sqrt(1.25);
  const double amp_needed = 1.0 / std::pow(0.01 * range, 2);  // sigma == threshold at the edge
  f.amplitude = cv::Mat(1, 101, CV_32FC1, cv::Scalar(static_cast<float>(amp_needed * 1.001)));
  ApplyTofAccuracyFilter(f, m, t);
  EXPECT_EQ(f.valid.at<std::uint8_t>(0, 100), 255);
  EXPECT_EQ(f.valid.at<std::uint8_t>(0, 50), 0);  // on axis the range is shorter: stricter
}

TEST(TofAccuracy, MissingOrMismatchedAmplitudeIsAnError) {
  Frame f = MakeFrame(4, 3);
  try {
    ApplyTofAccuracyFilter(f);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synthetic/tof/0001"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("amplitude"), std::string::npos);
  }
  f.amplitude = cv::Mat(2, 4, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_THROW(ApplyTofAccuracyFilter(f), InputError);
  f.amplitude = cv::Mat(3, 4, CV_16UC1, cv::Scalar(5000));  // integer amplitudes are converted
  EXPECT_NO_THROW(ApplyTofAccuracyFilter(f));
}

TEST(IntegrationTimeController, ConvergesOnProportionalSensor) {
  // Simulated sensor: mean intensity = s * c (c in ms), the seed's set point 15000.
  for (double s : {500.0, 1500.0, 6000.0}) {
    IntegrationTimeOptions o;
    o.set_point = 15000.0;
    o.gain = 1.0 / (2.0 * s);  // V_p * s = 0.5
    o.initial = 1.0;
    o.min = 0.05;
    o.max = 100.0;
    IntegrationTimeController ctl(o);
    double c = ctl.Current();
    for (int frame = 0; frame < 60; ++frame) c = ctl.Update(s * c);
    EXPECT_NEAR(s * c, 15000.0, 1e-6) << "s = " << s;
    EXPECT_NEAR(ctl.LastDeviation(), 0.0, 1e-5);
  }
  // With V_p * s = 1.5 it still converges (oscillating); > 2 it would not.
  IntegrationTimeOptions o;
  o.gain = 1.5 / 1000.0;
  o.initial = 1.0;
  IntegrationTimeController ctl(o);
  double c = ctl.Current();
  for (int frame = 0; frame < 200; ++frame) c = ctl.Update(1000.0 * c);
  EXPECT_NEAR(c, 15.0, 1e-6);
}

TEST(IntegrationTimeController, FollowsTheSeedUpdateAndClamps) {
  IntegrationTimeOptions o;
  o.set_point = 100.0;
  o.gain = 0.01;
  o.initial = 5.0;
  o.min = 1.0;
  o.max = 10.0;
  IntegrationTimeController ctl(o);
  EXPECT_DOUBLE_EQ(ctl.Update(150.0), 5.0 - 0.01 * 50.0);  // c1 = c0 - Vp (I - Ia)
  EXPECT_DOUBLE_EQ(ctl.LastDeviation(), 50.0);
  EXPECT_DOUBLE_EQ(ctl.Update(1.0e6), 1.0);    // clamped at min (saturated scene)
  EXPECT_DOUBLE_EQ(ctl.Update(-1.0e6), 10.0);  // clamped at max
  EXPECT_THROW(ctl.Update(std::numeric_limits<double>::quiet_NaN()), InputError);
  o.gain = 0.0;
  EXPECT_THROW(IntegrationTimeController{o}, InputError);
  o.gain = 0.01;
  o.initial = 20.0;
  EXPECT_THROW(IntegrationTimeController{o}, InputError);
}

TEST(IntegrationTimeController, MeanIntensityOfImage) {
  cv::Mat img(2, 2, CV_16UC1, cv::Scalar(100));
  img.at<std::uint16_t>(0, 0) = 500;
  EXPECT_DOUBLE_EQ(MeanIntensity(img), 200.0);
  EXPECT_THROW(MeanIntensity(cv::Mat()), InputError);
}

}  // namespace
}  // namespace cairn
