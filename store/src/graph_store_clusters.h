#pragma once
// The cluster summaries of a keyframe as a blob (graph_store.h): per cluster, 56 bytes in
// little-endian order whatever the host: id (uint32), keypoint_count (uint32), centroid x y z and
// extent x y z (IEEE-754 binary64 bit patterns, so every value round-trips exactly). Internal.

#include <cstdint>
#include <optional>
#include <vector>

#include "cairn/graph/keyframe_records.h"

namespace cairn::internal {

inline constexpr std::size_t kClusterSummaryBytes = 56;

std::vector<std::uint8_t> EncodeClusters(const std::vector<ClusterSummary>& clusters);
// std::nullopt when the blob's size is not a multiple of kClusterSummaryBytes.
std::optional<std::vector<ClusterSummary>> DecodeClusters(const std::vector<std::uint8_t>& blob);

}  // namespace cairn::internal
