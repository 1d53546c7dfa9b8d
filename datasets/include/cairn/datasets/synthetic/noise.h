#pragma once
// Fast deterministic random numbers for per-pixel sensor noise. A 640x480 structured-light frame
// needs 15 normal deviates per pixel (4.6 million); Box-Muller on std::mt19937_64 spent ~120 ms per
// frame on them (log, sqrt, sincos and the twister), the ziggurat below ~10 ms. The deviates are
// exact standard normals as before, only drawn differently; the same seed gives the same numbers on
// every platform (no std::*_distribution, no libm in the fast path).
//
// Scene generation keeps synthetic::Rng (scene.h): changing its stream would change the scenes.

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace cairn::synthetic {

// splitmix64 (Steele, Lea and Flood 2014): a Weyl counter through a strong 64-bit mixer. Passes
// BigCrush; one multiply-xorshift chain per number.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t operator()() { return Next(state_); }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>((*this)() >> 11) * (1.0 / 9007199254740992.0); }
  // The generator as a function of an explicit state, for loops that keep the state in a register.
  static std::uint64_t Next(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

// Standard normal deviates by the ziggurat method (Marsaglia and Tsang 2000, 256 layers) with the
// layer index, the sign and the abscissa taken from disjoint bits of one 64-bit splitmix64 draw
// (Doornik 2005: reusing the same bits correlates them). About 99 % of the draws take the fast path
// (one table comparison and one multiply, branch-free sign); the rest fall back to the exact wedge
// test or the exact tail (Marsaglia 1964), so the distribution is N(0, 1) without approximation.
class NormalSampler {
 public:
  explicit NormalSampler(std::uint64_t seed);
  double operator()() { return Draw(state_); }
  // n deviates into out (the same numbers as n calls).
  void Fill(double* out, std::size_t n) {
    std::uint64_t state = state_;  // a local: stays in a register in the loop
    for (std::size_t i = 0; i < n; ++i) out[i] = Draw(state);
    state_ = state;
  }

  struct Tables {
    std::uint64_t accept[256];  // fast path if the 53-bit abscissa is below this: x < x[i + 1]
    double scale[256];          // x[i] / 2^53: abscissa bits -> x in [0, x[i])
    double x[257];              // layer right edges, x[0] = v / f(r), x[1] = r, ..., x[256] = 0
    double f[257];              // exp(-x^2 / 2) at the edges
  };

 private:
  struct SlowResult {
    double value;
    std::uint64_t state;
  };
  static SlowResult Slow(std::uint64_t u, std::uint64_t state, const Tables& t);

  double Draw(std::uint64_t& state) const {
    const std::uint64_t u = SplitMix64::Next(state);
    const unsigned layer = static_cast<unsigned>(u & 0xFFu);
    const std::uint64_t j = u >> 11;  // 53-bit abscissa, independent of the layer and sign bits
    if (j < tables_->accept[layer]) {
      // Signed conversion: j < 2^53, and int64 -> double is one instruction (uint64 is not).
      const double x = static_cast<double>(static_cast<std::int64_t>(j)) * tables_->scale[layer];
      // Bit 8 of u becomes the sign bit (x >= 0): a branch here would mispredict half the time.
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      bits |= (u & 0x100u) << 55;
      double signed_x;
      std::memcpy(&signed_x, &bits, sizeof bits);
      return signed_x;
    }
    const SlowResult r = Slow(u, state, *tables_);
    state = r.state;
    return r.value;
  }

  std::uint64_t state_;
  const Tables* tables_;
};

}  // namespace cairn::synthetic
