#pragma once
// OpenCV's FLANN draws the random choices of its index builds (the split dimensions of the
// randomised kd-trees, the bits of the LSH tables) from cv::theRNG(), the calling thread's
// generator, which everything else in OpenCV advances too. Without a fixed seed an index built
// after other work differs from one built first, and a trajectory depends on what the process did
// earlier (a sequence run second in a process would match differently from the same sequence run
// alone).

#include <cstdint>

#include <opencv2/core.hpp>

namespace cairn::internal {

/// While alive, cv::theRNG() is a generator with a fixed seed, so a FLANN index built in its scope
/// depends on its data only; the thread's own generator is back in its state on destruction, so the
/// rest of the program sees no difference.
class ScopedFlannSeed {
 public:
  explicit ScopedFlannSeed(std::uint64_t seed = 0x5EEDF1A2ULL) : saved_(cv::theRNG()) {
    cv::theRNG() = cv::RNG(seed);
  }
  ~ScopedFlannSeed() { cv::theRNG() = saved_; }
  ScopedFlannSeed(const ScopedFlannSeed&) = delete;
  ScopedFlannSeed& operator=(const ScopedFlannSeed&) = delete;

 private:
  cv::RNG saved_;
};

}  // namespace cairn::internal
