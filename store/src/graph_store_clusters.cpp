#include "graph_store_clusters.h"

#include <cstring>

namespace cairn::internal {
namespace {

void PutU64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}
void PutU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}
void PutDouble(std::vector<std::uint8_t>& out, double d) {
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  PutU64(out, bits);
}
std::uint64_t GetU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int b = 0; b < 8; ++b) v |= std::uint64_t{p[b]} << (8 * b);
  return v;
}
std::uint32_t GetU32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int b = 0; b < 4; ++b) v |= std::uint32_t{p[b]} << (8 * b);
  return v;
}
double GetDouble(const std::uint8_t* p) {
  const std::uint64_t bits = GetU64(p);
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

}  // namespace

std::vector<std::uint8_t> EncodeClusters(const std::vector<ClusterSummary>& clusters) {
  std::vector<std::uint8_t> out;
  out.reserve(clusters.size() * kClusterSummaryBytes);
  for (const ClusterSummary& c : clusters) {
    PutU32(out, c.id);
    PutU32(out, c.keypoint_count);
    for (int i = 0; i < 3; ++i) PutDouble(out, c.centroid[i]);
    for (int i = 0; i < 3; ++i) PutDouble(out, c.extent[i]);
  }
  return out;
}

std::optional<std::vector<ClusterSummary>> DecodeClusters(const std::vector<std::uint8_t>& blob) {
  if (blob.size() % kClusterSummaryBytes != 0) return std::nullopt;
  std::vector<ClusterSummary> clusters(blob.size() / kClusterSummaryBytes);
  const std::uint8_t* p = blob.data();
  for (ClusterSummary& c : clusters) {
    c.id = GetU32(p);
    c.keypoint_count = GetU32(p + 4);
    for (int i = 0; i < 3; ++i) c.centroid[i] = GetDouble(p + 8 + 8 * i);
    for (int i = 0; i < 3; ++i) c.extent[i] = GetDouble(p + 32 + 8 * i);
    p += kClusterSummaryBytes;
  }
  return clusters;
}

}  // namespace cairn::internal
