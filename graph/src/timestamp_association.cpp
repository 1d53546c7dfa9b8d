// Timestamp association of two trajectories (graph/timestamp_association.h).

#include "cairn/graph/timestamp_association.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

void CheckFinite(double value, const char* name) {
  if (!std::isfinite(value)) throw InputError(std::string(name) + " must be finite");
}

}  // namespace

void CheckIncreasingTimestamps(const Trajectory& trajectory, const char* what) {
  for (std::size_t k = 1; k < trajectory.size(); ++k) {
    if (!(trajectory[k].timestamp > trajectory[k - 1].timestamp)) {
      throw InputError(std::string(what) + " trajectory is not sorted by strictly increasing " +
                       "timestamp (pose " + std::to_string(k) + ")");
    }
  }
}

std::vector<std::pair<std::size_t, std::size_t>> AssociateByTimestamp(const Trajectory& first,
                                                                      const Trajectory& second,
                                                                      double max_difference,
                                                                      double offset) {
  CheckFinite(max_difference, "AssociateByTimestamp: max_difference");
  CheckFinite(offset, "AssociateByTimestamp: offset");
  CheckIncreasingTimestamps(first, "AssociateByTimestamp: first");
  CheckIncreasingTimestamps(second, "AssociateByTimestamp: second");

  // Candidate generation. For a fixed a, d(b) = a - (b + offset) is non-increasing in b (IEEE
  // rounding is monotone), so the b with -max_difference < d(b) < max_difference form one
  // contiguous run of `second`; find its start by bisection with the exact predicate and walk it.
  struct Candidate {
    double difference;
    std::size_t i;
    std::size_t j;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(std::max(first.size(), second.size()));
  for (std::size_t i = 0; i < first.size(); ++i) {
    const double a = first[i].timestamp;
    const auto start = std::partition_point(
        second.begin(), second.end(),
        [&](const StampedPose& b) { return !(a - (b.timestamp + offset) < max_difference); });
    for (auto it = start; it != second.end(); ++it) {
      const double d = a - (it->timestamp + offset);
      if (!(d > -max_difference)) break;
      const double abs_d = std::abs(d);
      if (abs_d < max_difference) {
        candidates.push_back({abs_d, i, static_cast<std::size_t>(it - second.begin())});
      }
    }
  }
  // Python sorts (|d|, a, b) tuples; the stamps are strictly increasing, so (|d|, i, j) is the same
  // order.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(x.difference, x.i, x.j) < std::tie(y.difference, y.i, y.j);
  });
  std::vector<bool> first_used(first.size(), false);
  std::vector<bool> second_used(second.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const Candidate& c : candidates) {
    if (first_used[c.i] || second_used[c.j]) continue;
    first_used[c.i] = true;
    second_used[c.j] = true;
    matches.emplace_back(c.i, c.j);
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

}  // namespace cairn
