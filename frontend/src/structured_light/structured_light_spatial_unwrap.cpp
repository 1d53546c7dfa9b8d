// Quality-guided spatial phase unwrapping: the single-period fallback (see structured_light.h).
// Correct only on continuous surfaces: a region is unwrapped relative to its best pixel, and its
// absolute fringe order is chosen so that most of its pixels triangulate inside the depth range.
#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>
#include <vector>

#include "structured_light_internal.h"

namespace cairn::internal {
namespace {
constexpr double kTwoPi = 6.28318530717958647692;

struct QueueItem {
  float quality;
  int index;
  double phase;  // unwrapped phase proposed by the neighbour that queued it
  bool operator<(const QueueItem& o) const { return quality < o.quality; }
};
}  // namespace

void SpatialUnwrapAndTriangulate(const FringeDecoder& decoder, const cv::Mat& candidate,
                                 DecodedFringes* out) {
  const int W = candidate.cols, H = candidate.rows, N = W * H;
  const cv::Mat& wrapped = out->wrapped_phase;
  const cv::Mat& quality = out->modulation;
  std::vector<int> component(static_cast<std::size_t>(N), -1);
  std::vector<double> unwrapped(static_cast<std::size_t>(N), 0.0);

  // Seeds in order of decreasing quality.
  std::vector<std::pair<float, int>> order;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u)
      if (candidate.at<unsigned char>(v, u)) order.emplace_back(quality.at<float>(v, u), v * W + u);
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });

  std::vector<std::vector<int>> members;
  std::priority_queue<QueueItem> queue;
  for (const auto& seed : order) {
    if (component[seed.second] >= 0) continue;
    const int id = static_cast<int>(members.size());
    members.emplace_back();
    queue.push({seed.first, seed.second, wrapped.at<float>(seed.second / W, seed.second % W)});
    while (!queue.empty()) {
      const QueueItem item = queue.top();
      queue.pop();
      if (component[item.index] >= 0) continue;
      component[item.index] = id;
      unwrapped[item.index] = item.phase;
      members[id].push_back(item.index);
      const int u = item.index % W, v = item.index / W;
      const int nu[4] = {u - 1, u + 1, u, u};
      const int nv[4] = {v, v, v - 1, v + 1};
      for (int n = 0; n < 4; ++n) {
        if (nu[n] < 0 || nv[n] < 0 || nu[n] >= W || nv[n] >= H) continue;
        const int j = nv[n] * W + nu[n];
        if (component[j] >= 0 || !candidate.at<unsigned char>(nv[n], nu[n])) continue;
        const double w = wrapped.at<float>(nv[n], nu[n]);
        const double phase = w + kTwoPi * std::round((item.phase - w) / kTwoPi);
        queue.push({quality.at<float>(nv[n], nu[n]), j, phase});
      }
    }
  }

  // Fringe order per region: the offset with the most pixels inside the projector and the depth
  // range (ties: mean depth nearest the middle of the range).
  const ProjectorCalibration& cal = decoder.calibration();
  const double period = cal.periods.back();
  const int max_order = static_cast<int>(std::ceil(cal.projector.width / period)) + 1;
  const double mid = 0.5 * (decoder.options().min_depth + decoder.options().max_depth);
  for (const auto& region : members) {
    // Evaluate on at most ~2000 pixels of the region.
    const std::size_t step = std::max<std::size_t>(1, region.size() / 2000);
    int best_k = 0;
    std::size_t best_count = 0;
    double best_dist = 1e300;
    for (int k = -max_order; k <= max_order; ++k) {
      std::size_t count = 0;
      double sum = 0.0;
      for (std::size_t i = 0; i < region.size(); i += step) {
        const int idx = region[i];
        double z;
        if (DepthFromAbsolutePhase(decoder, idx % W, idx / W, unwrapped[idx] + kTwoPi * k, &z)) {
          ++count;
          sum += z;
        }
      }
      if (count == 0) continue;
      const double dist = std::abs(sum / count - mid);
      if (count > best_count || (count == best_count && dist < best_dist)) {
        best_k = k;
        best_count = count;
        best_dist = dist;
      }
    }
    for (int idx : region) {
      const int u = idx % W, v = idx / W;
      const double phase = unwrapped[idx] + kTwoPi * best_k;
      out->unwrapped_phase.at<float>(v, u) = static_cast<float>(phase);
      double z;
      if (best_count > 0 && DepthFromAbsolutePhase(decoder, u, v, phase, &z)) {
        out->depth.at<float>(v, u) = static_cast<float>(z);
        out->valid.at<unsigned char>(v, u) = 255;
      }
    }
  }
}

}  // namespace cairn::internal
