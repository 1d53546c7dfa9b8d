#include "cairn/frontend/dsig.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <opencv2/flann.hpp>

#include "cairn/graph/error.h"
#include "flann_seed.h"

namespace cairn {

namespace {

// The downsampled range image: per block, the median of the valid depths (robust to the flying
// pixels at edges); 0 where a block has no valid depth.
cv::Mat DownsampleDepth(const cv::Mat& depth, const cv::Mat& valid, int factor, float min_d,
                        float max_d) {
  cv::Mat small(depth.rows / factor, depth.cols / factor, CV_32FC1, cv::Scalar(0));
  std::vector<float> block;
  block.reserve(static_cast<std::size_t>(factor * factor));
  for (int r = 0; r < small.rows; ++r)
    for (int c = 0; c < small.cols; ++c) {
      block.clear();
      for (int dr = 0; dr < factor; ++dr) {
        const float* d = depth.ptr<float>(r * factor + dr) + c * factor;
        const unsigned char* ok =
            valid.empty() ? nullptr : valid.ptr<unsigned char>(r * factor + dr) + c * factor;
        for (int dc = 0; dc < factor; ++dc)
          if ((ok == nullptr || ok[dc] != 0) && d[dc] >= min_d && d[dc] <= max_d &&
              std::isfinite(d[dc]))
            block.push_back(d[dc]);
      }
      if (2 * block.size() < static_cast<std::size_t>(factor * factor)) continue;  // mostly empty
      std::nth_element(block.begin(), block.begin() + static_cast<long>(block.size() / 2),
                       block.end());
      small.at<float>(r, c) = block[block.size() / 2];
    }
  return small;
}

}  // namespace

std::vector<float> DistanceSignature(const Eigen::Vector3d& keypoint,
                                     const std::vector<Eigen::Vector3d>& neighbours,
                                     const DsigOptions& options) {
  // Equal-count bins of the sorted distances, by counting sort into 1 mm cells: the bin means are
  // exact to the cell width (far below the sensor noise), and the cost is linear in the neighbours.
  constexpr double kCell = 0.001;
  const int cells = static_cast<int>(std::ceil(options.radius_m / kCell)) + 1;
  std::vector<int> count(static_cast<std::size_t>(cells), 0);
  std::vector<double> sum(static_cast<std::size_t>(cells), 0.0);
  const double r2 = options.radius_m * options.radius_m;
  std::size_t n = 0;
  for (const Eigen::Vector3d& p : neighbours) {
    const double d2 = (p - keypoint).squaredNorm();
    if (d2 > r2 || d2 <= 0.0) continue;
    const double d = std::sqrt(d2);
    const auto cell = static_cast<std::size_t>(std::min(cells - 1, static_cast<int>(d / kCell)));
    ++count[cell];
    sum[cell] += d;
    ++n;
  }
  const std::size_t bins = static_cast<std::size_t>(options.bins);
  if (n < std::max<std::size_t>(bins, static_cast<std::size_t>(options.min_neighbours))) return {};
  // Bin k holds the sorted distances [k n / bins, (k + 1) n / bins); a cell split between two bins
  // gives each its share at the cell's mean distance.
  std::vector<float> signature(bins, 0.0F);
  std::size_t cell = 0, used_in_cell = 0;
  for (std::size_t k = 0; k < bins; ++k) {
    std::size_t need = (k + 1) * n / bins - k * n / bins;
    const std::size_t size = need;
    double total = 0;
    while (need > 0) {
      while (static_cast<std::size_t>(count[cell]) == used_in_cell) ++cell, used_in_cell = 0;
      const std::size_t take = std::min(need, static_cast<std::size_t>(count[cell]) - used_in_cell);
      total += static_cast<double>(take) * sum[cell] / count[cell];
      used_in_cell += take;
      need -= take;
    }
    signature[k] = static_cast<float>(total / static_cast<double>(size));
  }
  return signature;
}

double SignatureEmd(const float* a, const float* b, int bins) {
  double sum = 0;
  for (int k = 0; k < bins; ++k) sum += std::abs(static_cast<double>(a[k]) - b[k]);
  return sum / bins;
}

DsigFeatures ComputeDsig(const cv::Mat& depth, const cv::Mat& valid, const PinholeCamera& camera,
                         const DsigOptions& options) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw InputError("dSig: depth must be a non-empty CV_32FC1 image (metres)");
  if (!valid.empty() && (valid.size() != depth.size() || valid.type() != CV_8UC1))
    throw InputError("dSig: the validity mask must be CV_8UC1 of the depth's size");
  if (options.downsample < 1 || options.grid_stride < 1 || options.bins < 1 ||
      !(options.radius_m > 0))
    throw InputError("dSig: downsample, grid_stride, bins and radius_m must be positive");
  const int f = options.downsample;
  const cv::Mat small = DownsampleDepth(depth, valid, f, options.min_depth_m, options.max_depth_m);
  // Pixel (c, r) of the downsampled image is centred on full-resolution pixel (c f + (f-1)/2, ...).
  auto full_pixel = [f](int c, int r) {
    return Eigen::Vector2f(static_cast<float>(c * f) + 0.5F * static_cast<float>(f - 1),
                           static_cast<float>(r * f) + 0.5F * static_cast<float>(f - 1));
  };
  DsigFeatures out;
  cv::Mat index(small.size(), CV_32SC1, cv::Scalar(-1));
  for (int r = 0; r < small.rows; ++r)
    for (int c = 0; c < small.cols; ++c) {
      const float z = small.at<float>(r, c);
      if (z <= 0) continue;
      const Eigen::Vector2f px = full_pixel(c, r);
      index.at<int>(r, c) = static_cast<int>(out.cloud.size());
      out.cloud.push_back(camera.Backproject(px.x(), px.y(), z));
    }
  const double focal_small = 0.5 * (camera.fx + camera.fy) / f;
  std::vector<std::vector<float>> rows;
  std::vector<Eigen::Vector3d> neighbours;
  for (int r = 0; r < small.rows; r += options.grid_stride)
    for (int c = 0; c < small.cols; c += options.grid_stride) {
      const int k = index.at<int>(r, c);
      if (k < 0) continue;
      const Eigen::Vector3d& p = out.cloud[static_cast<std::size_t>(k)];
      // Half-width of the window whose 3D width matches the sphere of interest at this depth.
      const int half = static_cast<int>(std::ceil(focal_small * options.radius_m / p.z()));
      neighbours.clear();
      for (int rr = std::max(0, r - half); rr <= std::min(small.rows - 1, r + half); ++rr)
        for (int cc = std::max(0, c - half); cc <= std::min(small.cols - 1, c + half); ++cc) {
          const int j = index.at<int>(rr, cc);
          if (j >= 0) neighbours.push_back(out.cloud[static_cast<std::size_t>(j)]);
        }
      std::vector<float> signature = DistanceSignature(p, neighbours, options);
      if (signature.empty()) continue;
      out.points.push_back(p);
      out.pixels.push_back(full_pixel(c, r));
      rows.push_back(std::move(signature));
    }
  out.signatures = cv::Mat(static_cast<int>(rows.size()), options.bins, CV_32F);
  for (std::size_t i = 0; i < rows.size(); ++i)
    std::copy(rows[i].begin(), rows[i].end(), out.signatures.ptr<float>(static_cast<int>(i)));
  return out;
}

struct DsigIndex::Impl {
  cv::Mat signatures;  // kept alive: FLANN searches the data it was built on
  std::unique_ptr<cv::flann::Index> index;
};

DsigIndex::DsigIndex(const DsigFeatures& features) : impl_(std::make_unique<Impl>()) {
  impl_->signatures = features.signatures;
  const internal::ScopedFlannSeed seed;  // the trees depend on the signatures only
  if (!impl_->signatures.empty())
    impl_->index = std::make_unique<cv::flann::Index>(
        impl_->signatures, cv::flann::KDTreeIndexParams(4), cvflann::FLANN_DIST_L1);
}
DsigIndex::DsigIndex(DsigIndex&&) noexcept = default;
DsigIndex& DsigIndex::operator=(DsigIndex&&) noexcept = default;
DsigIndex::~DsigIndex() = default;

int DsigIndex::size() const { return impl_ ? impl_->signatures.rows : 0; }
int DsigIndex::bins() const {
  return impl_ && !impl_->signatures.empty() ? impl_->signatures.cols : 0;
}

void DsigIndex::Nearest(const cv::Mat& queries, int k, cv::Mat* indices, cv::Mat* distances) const {
  if (size() == 0 || queries.empty() || k < 1) {
    *indices = cv::Mat();
    *distances = cv::Mat();
    return;
  }
  impl_->index->knnSearch(queries, *indices, *distances, k, cv::flann::SearchParams(64));
}

std::vector<KeypointMatch> MatchDsig(const DsigFeatures& a, const DsigIndex& b,
                                     const DsigOptions& options) {
  std::vector<KeypointMatch> matches;
  if (a.signatures.empty() || b.size() == 0) return matches;
  if (a.signatures.cols != b.bins()) throw InputError("dSig: signatures of different lengths");
  const int k = std::min(options.candidates, b.size());
  cv::Mat indices, distances;
  b.Nearest(a.signatures, k, &indices, &distances);
  struct Candidate {
    int a, b;
    float emd;
  };
  std::vector<Candidate> candidates;
  const float bins = static_cast<float>(a.signatures.cols);
  for (int i = 0; i < indices.rows; ++i)
    for (int j = 0; j < k; ++j) {
      const int target = indices.at<int>(i, j);
      if (target < 0) continue;
      const float emd = distances.at<float>(i, j) / bins;
      if (emd <= options.max_emd_m) candidates.push_back({i, target, emd});
    }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.emd < y.emd; });
  std::vector<bool> used_a(static_cast<std::size_t>(a.signatures.rows), false);
  std::vector<bool> used_b(static_cast<std::size_t>(b.size()), false);
  for (const Candidate& c : candidates) {
    if (used_a[static_cast<std::size_t>(c.a)] || used_b[static_cast<std::size_t>(c.b)]) continue;
    used_a[static_cast<std::size_t>(c.a)] = used_b[static_cast<std::size_t>(c.b)] = true;
    matches.push_back({c.a, c.b, c.emd});
  }
  return matches;
}

std::vector<KeypointMatch> MatchDsig(const DsigFeatures& a, const DsigFeatures& b,
                                     const DsigOptions& options) {
  if (a.signatures.empty() || b.signatures.empty()) return {};
  if (a.signatures.cols != b.signatures.cols)
    throw InputError("dSig: signatures of different lengths");
  return MatchDsig(a, DsigIndex(b), options);
}

}  // namespace cairn
