#pragma once
// Timestamp association of two trajectories, the rule of the TUM RGB-D benchmark's associate.py:
// used to pair colour and depth images of a TUM folder and, by the trajectory metrics
// (evaluation/trajectory_metrics.h), estimated and ground-truth poses.
// Units: timestamps, offsets and windows in seconds.

#include <cstddef>
#include <utility>
#include <vector>

#include "cairn/graph/trajectory.h"

namespace cairn {

// Associates the poses of two trajectories by timestamp, as TUM's associate.py does:
//  - candidates are all pairs (a in first, b in second) with |a - (b + offset)| < max_difference;
//  - candidates are taken in order of increasing |a - (b + offset)| (ties: smaller a, then
//    smaller b), skipping any whose a or b is already matched (one-to-one);
//  - the matches are returned sorted by time.
// Returns pairs (index into first, index into second). Both trajectories must be sorted by
// strictly increasing timestamp (as ReadTumTrajectory returns them); otherwise InputError.
// Runs in O((N + M + C) log C) for C candidates: only stamps inside the window are visited.
// offset and max_difference in seconds; offset is added to the second trajectory's stamps.
// Throws InputError naming `what` ("RPE: estimate") and the first offending pose when the
// timestamps of `trajectory` are not strictly increasing.
void CheckIncreasingTimestamps(const Trajectory& trajectory, const char* what);

std::vector<std::pair<std::size_t, std::size_t>> AssociateByTimestamp(const Trajectory& first,
                                                                      const Trajectory& second,
                                                                      double max_difference = 0.02,
                                                                      double offset = 0.0);

}  // namespace cairn
