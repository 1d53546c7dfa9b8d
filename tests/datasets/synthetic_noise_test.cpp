// The ziggurat normal sampler (synthetic/noise.h): exact N(0, 1) statistics, determinism per seed.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "cairn/datasets/synthetic/noise.h"

namespace cairn::synthetic {
namespace {

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(SyntheticNoise, NormalSamplerMatchesTheStandardNormal) {
  NormalSampler gauss(12345);
  const std::size_t n = 4000000;
  std::vector<double> x(n);
  gauss.Fill(x.data(), n);
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0, lag = 0;
  std::size_t beyond3 = 0, beyond4 = 0;
  constexpr int kBins = 64;  // 0.125 wide over [-4, 4)
  std::vector<double> hist(kBins, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = x[i];
    s1 += v;
    s2 += v * v;
    s3 += v * v * v;
    s4 += v * v * v * v;
    if (i > 0) lag += v * x[i - 1];
    beyond3 += std::abs(v) > 3.0;
    beyond4 += std::abs(v) > 4.0;
    const int b = static_cast<int>(std::floor((v + 4.0) * 8.0));
    if (b >= 0 && b < kBins) ++hist[b];
  }
  const double N = static_cast<double>(n);
  // Standard errors: mean 1/sqrt(n) = 5e-4, variance sqrt(2/n) = 7e-4, skewness sqrt(15/n) = 2e-3,
  // kurtosis sqrt(96/n) = 5e-3, lag-1 correlation 5e-4. Bounds at about 5 sigma.
  EXPECT_NEAR(s1 / N, 0.0, 3e-3);
  EXPECT_NEAR(s2 / N, 1.0, 4e-3);
  EXPECT_NEAR(s3 / N, 0.0, 1e-2);
  EXPECT_NEAR(s4 / N, 3.0, 3e-2);
  EXPECT_NEAR(lag / N, 0.0, 3e-3);
  EXPECT_NEAR(beyond3 / N, 2.0 * (1.0 - NormalCdf(3.0)), 1.5e-4);  // 2.70e-3, sd 2.6e-5
  EXPECT_NEAR(beyond4 / N, 2.0 * (1.0 - NormalCdf(4.0)), 3e-5);    // 6.33e-5, sd 4e-6
  // Chi-square over the bins (63 degrees of freedom: mean 63, sd 11).
  double chi2 = 0;
  for (int b = 0; b < kBins; ++b) {
    const double lo = -4.0 + b / 8.0, hi = lo + 0.125;
    const double expected = N * (NormalCdf(hi) - NormalCdf(lo));
    chi2 += (hist[b] - expected) * (hist[b] - expected) / expected;
  }
  EXPECT_LT(chi2, 63 + 5 * 11) << "the histogram departs from the normal density";
}

TEST(SyntheticNoise, NormalSamplerIsDeterministicPerSeed) {
  NormalSampler a(7), b(7), c(8);
  std::vector<double> fa(1000), fb(1000), fc(1000);
  a.Fill(fa.data(), fa.size());
  for (double& v : fb) v = b();  // Fill and single draws give the same numbers
  c.Fill(fc.data(), fc.size());
  EXPECT_EQ(fa, fb);
  EXPECT_NE(fa, fc);
  // Nearby seeds give unrelated streams (the seed is mixed before use).
  double dot = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) dot += fa[i] * fc[i];
  EXPECT_LT(std::abs(dot / fa.size()), 0.15);
}

TEST(SyntheticNoise, SplitMixUniformIsInTheUnitInterval) {
  SplitMix64 rng(3);
  double sum = 0, lo = 1, hi = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.005);
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1.0 - 1e-3);
}

}  // namespace
}  // namespace cairn::synthetic
