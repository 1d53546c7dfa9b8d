// Ziggurat normal sampler (synthetic/noise.h).

#include "cairn/datasets/synthetic/noise.h"

#include <cmath>

namespace cairn::synthetic {
namespace {

// 256 layers of equal area v; the base layer is [0, v / f(r)] x [0, f(r)] and holds the tail x > r.
constexpr double kR = 3.6541528853610088;
constexpr double kV = 4.92867323399e-3;

NormalSampler::Tables MakeTables() {
  NormalSampler::Tables t{};
  auto f = [](double x) { return std::exp(-0.5 * x * x); };
  t.x[0] = kV / f(kR);
  t.x[1] = kR;
  for (int i = 1; i < 255; ++i) t.x[i + 1] = std::sqrt(-2.0 * std::log(kV / t.x[i] + f(t.x[i])));
  t.x[256] = 0.0;
  for (int i = 0; i <= 256; ++i) t.f[i] = f(t.x[i]);
  constexpr double kTwo53 = 9007199254740992.0;
  for (int i = 0; i < 256; ++i) {
    t.accept[i] = static_cast<std::uint64_t>(t.x[i + 1] / t.x[i] * kTwo53);
    t.scale[i] = t.x[i] / kTwo53;
  }
  return t;
}

const NormalSampler::Tables& SharedTables() {
  static const NormalSampler::Tables kTables = MakeTables();
  return kTables;
}

}  // namespace

// The seed goes through the mixer once so that nearby seeds start far apart in the Weyl sequence.
NormalSampler::NormalSampler(std::uint64_t seed)
    : state_(SplitMix64(seed)()), tables_(&SharedTables()) {}

NormalSampler::SlowResult NormalSampler::Slow(std::uint64_t u, std::uint64_t state,
                                              const Tables& t) {
  auto uniform = [&state] {
    return static_cast<double>(SplitMix64::Next(state) >> 11) * (1.0 / 9007199254740992.0);
  };
  for (;;) {
    const unsigned layer = static_cast<unsigned>(u & 0xFFu);
    const double sign = (u & 0x100u) ? -1.0 : 1.0;
    const std::uint64_t j = u >> 11;
    const double x = static_cast<double>(j) * t.scale[layer];
    if (j < t.accept[layer]) return {sign * x, state};
    if (layer == 0) {
      // The tail beyond r (Marsaglia 1964): exact, by rejection from an exponential.
      double a, b;
      do {
        a = -std::log(1.0 - uniform()) / kR;
        b = -std::log(1.0 - uniform());
      } while (b + b < a * a);
      return {sign * (kR + a), state};
    }
    // The wedge between the layer's inner rectangle and the curve.
    const double y = t.f[layer] + uniform() * (t.f[layer + 1] - t.f[layer]);
    if (y < std::exp(-0.5 * x * x)) return {sign * x, state};
    u = SplitMix64::Next(state);
  }
}

}  // namespace cairn::synthetic
