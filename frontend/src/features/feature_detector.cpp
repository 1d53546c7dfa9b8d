#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "cairn/frontend/features.h"
#include "cairn/graph/error.h"

namespace cairn {

const char* ToString(DetectorKind kind) {
  switch (kind) {
    case DetectorKind::kSift:
      return "sift";
    case DetectorKind::kOrb:
      return "orb";
    case DetectorKind::kAkaze:
      return "akaze";
  }
  return "unknown";
}

std::optional<DetectorKind> DetectorKindFromString(const std::string& text) {
  for (DetectorKind k : {DetectorKind::kSift, DetectorKind::kOrb, DetectorKind::kAkaze})
    if (text == ToString(k)) return k;
  return std::nullopt;
}

struct FeatureDetector::Impl {
  cv::Ptr<cv::Feature2D> feature2d;
};

namespace {

cv::Ptr<cv::Feature2D> MakeFeature2D(const FeatureOptions& o) {
  switch (o.detector) {
    case DetectorKind::kSift: {  // a spread or prioritised budget is selected among the detections
      int n = o.max_features;
      if (o.max_features > 0 && o.spread_cell_px > 0)
        n = 0;
      else if (o.max_features > 0 && o.priority_features > 0)
        n = o.priority_candidates > 0 ? std::max(o.priority_candidates, o.max_features) : 0;
      return cv::SIFT::create(n, 3, o.sift_contrast_threshold);
    }
    case DetectorKind::kOrb: {
      const int n = o.max_features > 0 ? o.max_features : 5000;
      return cv::ORB::create(n, 1.2F, 8, 19, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                             static_cast<int>(o.orb_fast_threshold));
    }
    case DetectorKind::kAkaze:
      return cv::AKAZE::create();
  }
  throw InputError("feature options: unknown detector");
}

// Depth under a keypoint: the pixel's own depth when valid, else the nearest valid depth of its
// 3x3 neighbourhood (keypoints sit on corners, where one pixel is often missing).
bool DepthAt(const cv::Mat& depth, const cv::Mat& valid, const cv::Point2f& p, float* z) {
  const int u0 = static_cast<int>(std::lround(p.x));
  const int v0 = static_cast<int>(std::lround(p.y));
  if (u0 < 0 || v0 < 0 || u0 >= depth.cols || v0 >= depth.rows) return false;
  auto ok = [&](int u, int v) {
    if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) return false;
    const float d = depth.at<float>(v, u);
    if (!(d > 0.0F) || !std::isfinite(d)) return false;
    return valid.empty() || valid.at<unsigned char>(v, u) != 0;
  };
  if (ok(u0, v0)) {
    *z = depth.at<float>(v0, u0);
    return true;
  }
  float best = 0.0F;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du)
      if (ok(u0 + du, v0 + dv)) {
        const float d = depth.at<float>(v0 + dv, u0 + du);
        if (best == 0.0F || d < best) best = d;  // the nearer surface owns a corner
      }
  *z = best;
  return best > 0.0F;
}

// The indices of the keypoints kept, at most `budget` (FeatureOptions::spread_cell_px): with
// cell_px > 0, the strongest of each cell_px square cell of the image first, up to an equal share
// of the budget, then the strongest of the rest; with cell_px <= 0, the strongest.
std::vector<int> SelectKeypoints(const std::vector<cv::KeyPoint>& keypoints, int budget,
                                 cv::Size image, double cell_px) {
  std::vector<int> order(keypoints.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  // Ties broken by index, so the selection does not depend on the sort's implementation.
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return keypoints[a].response > keypoints[b].response; });
  if (static_cast<int>(order.size()) <= budget) return order;
  if (!(cell_px > 0.0)) {
    order.resize(static_cast<std::size_t>(budget));
    return order;
  }
  const int columns = std::max(1, static_cast<int>(std::ceil(image.width / cell_px)));
  const int rows = std::max(1, static_cast<int>(std::ceil(image.height / cell_px)));
  const int share = std::max(1, budget / (columns * rows));
  std::vector<int> in_cell(static_cast<std::size_t>(columns * rows), 0);
  std::vector<bool> kept(keypoints.size(), false);
  std::vector<int> selected;
  selected.reserve(static_cast<std::size_t>(budget));
  for (int i : order) {
    if (static_cast<int>(selected.size()) >= budget) break;
    const cv::Point2f& p = keypoints[static_cast<std::size_t>(i)].pt;
    const int c = std::clamp(static_cast<int>(p.x / cell_px), 0, columns - 1);
    const int r = std::clamp(static_cast<int>(p.y / cell_px), 0, rows - 1);
    int& n = in_cell[static_cast<std::size_t>(r * columns + c)];
    if (n >= share) continue;
    ++n;
    kept[static_cast<std::size_t>(i)] = true;
    selected.push_back(i);
  }
  for (int i : order) {
    if (static_cast<int>(selected.size()) >= budget) break;
    if (!kept[static_cast<std::size_t>(i)]) selected.push_back(i);
  }
  return selected;
}

// Appends to `selected` the strongest keypoints inside `priority` (CV_8UC1, at the keypoints'
// scale) not selected yet, at most `extra` (FeatureOptions::priority_features).
void AddPriorityKeypoints(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& priority,
                          int extra, std::vector<int>* selected) {
  if (priority.empty() || extra <= 0) return;
  std::vector<bool> kept(keypoints.size(), false);
  for (int i : *selected) kept[static_cast<std::size_t>(i)] = true;
  std::vector<int> candidates;
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    if (kept[i]) continue;
    const cv::Point2f& p = keypoints[i].pt;
    const int u = std::clamp(static_cast<int>(std::lround(p.x)), 0, priority.cols - 1);
    const int v = std::clamp(static_cast<int>(std::lround(p.y)), 0, priority.rows - 1);
    if (priority.at<unsigned char>(v, u) != 0) candidates.push_back(static_cast<int>(i));
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](int a, int b) { return keypoints[a].response > keypoints[b].response; });
  if (static_cast<int>(candidates.size()) > extra)
    candidates.resize(static_cast<std::size_t>(extra));
  selected->insert(selected->end(), candidates.begin(), candidates.end());
}

void CheckImages(const cv::Mat& grey, const cv::Mat& mask, const cv::Mat& depth,
                 const cv::Mat& valid, const cv::Mat& priority) {
  if (grey.empty()) throw InputError("feature detection: the image is empty");
  if (grey.type() != CV_8UC1)
    throw InputError("feature detection: the image must be 8-bit grey (CV_8UC1)");
  auto same_size = [&](const cv::Mat& m, const char* name) {
    if (!m.empty() && m.size() != grey.size())
      throw InputError(std::string("feature detection: ") + name + " is " + std::to_string(m.cols) +
                       "x" + std::to_string(m.rows) + ", the image " + std::to_string(grey.cols) +
                       "x" + std::to_string(grey.rows));
  };
  same_size(mask, "the mask");
  same_size(priority, "the priority mask");
  same_size(depth, "the depth image");
  same_size(valid, "the validity mask");
  if (!mask.empty() && mask.type() != CV_8UC1)
    throw InputError("feature detection: the mask must be CV_8UC1");
  if (!priority.empty() && priority.type() != CV_8UC1)
    throw InputError("feature detection: the priority mask must be CV_8UC1");
  if (!depth.empty() && depth.type() != CV_32FC1)
    throw InputError("feature detection: depth must be CV_32FC1 metres");
  if (!valid.empty() && valid.type() != CV_8UC1)
    throw InputError("feature detection: the validity mask must be CV_8UC1");
}

}  // namespace

FeatureDetector::FeatureDetector(const FeatureOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  if (options.max_features < 0) throw InputError("feature options: max_features must be >= 0");
  if (options.spread_cell_px < 0) throw InputError("feature options: spread_cell_px must be >= 0");
  if (options.priority_features < 0)
    throw InputError("feature options: priority_features must be >= 0");
  if (options.priority_candidates < 0)
    throw InputError("feature options: priority_candidates must be >= 0");
  if (!(options.detection_scale > 0.05 && options.detection_scale <= 1.0))
    throw InputError("feature options: detection_scale must be in (0.05, 1]");
  impl_->feature2d = MakeFeature2D(options);
}
FeatureDetector::~FeatureDetector() = default;
FeatureDetector::FeatureDetector(FeatureDetector&&) noexcept = default;
FeatureDetector& FeatureDetector::operator=(FeatureDetector&&) noexcept = default;

FeatureSet FeatureDetector::Detect(const cv::Mat& grey, const cv::Mat& mask, const cv::Mat& depth,
                                   const cv::Mat& valid, const PinholeCamera& camera,
                                   const cv::Mat& priority) const {
  CheckImages(grey, mask, depth, valid, priority);
  std::vector<cv::KeyPoint> cv_keypoints;
  cv::Mat descriptors;
  const double scale = options_.detection_scale;
  const bool capped = options_.max_features > 0 && options_.detector != DetectorKind::kOrb;
  const bool spread = capped && options_.spread_cell_px > 0;
  const bool prioritised = capped && options_.priority_features > 0 && !priority.empty();
  const bool sift = options_.detector == DetectorKind::kSift;
  // SIFT with a spread budget, or priority_features among all detections (MakeFeature2D made it
  // uncapped): every detection, the selection, then descriptors for those only (a second image
  // pyramid). With priority_candidates, the strongest candidates are described in one pass and
  // selected below (as AKAZE, which describes everything).
  const bool two_pass =
      sift && capped &&
      (spread || (options_.priority_features > 0 && options_.priority_candidates == 0));
  const bool select_after = capped && (options_.detector == DetectorKind::kAkaze ||
                                       (sift && !two_pass && options_.priority_features > 0));
  std::size_t primary = 0;  // the keypoints before the priority ones (Keypoint::priority)
  auto detect_and_compute = [&](const cv::Mat& image, const cv::Mat& image_mask,
                                const cv::Mat& image_priority) {
    if (!two_pass) {
      impl_->feature2d->detectAndCompute(image, image_mask, cv_keypoints, descriptors);
      return;
    }
    std::vector<cv::KeyPoint> all;
    impl_->feature2d->detect(image, all, image_mask);
    std::vector<int> order =
        SelectKeypoints(all, options_.max_features, image.size(), options_.spread_cell_px * scale);
    primary = order.size();
    AddPriorityKeypoints(all, image_priority, options_.priority_features, &order);
    for (int i : order) cv_keypoints.push_back(all[static_cast<std::size_t>(i)]);
    impl_->feature2d->compute(image, cv_keypoints, descriptors);
  };
  if (scale != 1.0) {
    cv::Mat small_grey, small_mask, small_priority;
    cv::resize(grey, small_grey, cv::Size(), scale, scale, cv::INTER_AREA);
    if (!mask.empty()) cv::resize(mask, small_mask, small_grey.size(), 0, 0, cv::INTER_NEAREST);
    if (prioritised)
      cv::resize(priority, small_priority, small_grey.size(), 0, 0, cv::INTER_NEAREST);
    detect_and_compute(small_grey, small_mask, small_priority);
    // Pixel centres: u_full = (u_small + 0.5) / scale - 0.5.
    for (cv::KeyPoint& k : cv_keypoints) {
      k.pt.x = static_cast<float>((k.pt.x + 0.5) / scale - 0.5);
      k.pt.y = static_cast<float>((k.pt.y + 0.5) / scale - 0.5);
      k.size = static_cast<float>(k.size / scale);
    }
  } else {
    detect_and_compute(grey, mask, prioritised ? priority : cv::Mat());
  }
  if (!two_pass) primary = cv_keypoints.size();
  if (select_after && static_cast<int>(cv_keypoints.size()) > options_.max_features) {
    // AKAZE has no cap of its own, SIFT's candidates are more than the budget: keep the strongest
    // responses (spread over the image when asked; the keypoints are at full resolution here), then
    // the strongest of the rest inside the priority mask.
    std::vector<int> order = SelectKeypoints(cv_keypoints, options_.max_features, grey.size(),
                                             spread ? options_.spread_cell_px : 0.0);
    primary = order.size();
    if (prioritised)
      AddPriorityKeypoints(cv_keypoints, priority, options_.priority_features, &order);
    std::vector<cv::KeyPoint> kept;
    cv::Mat kept_desc(static_cast<int>(order.size()), descriptors.cols, descriptors.type());
    for (std::size_t i = 0; i < order.size(); ++i) {
      kept.push_back(cv_keypoints[order[i]]);
      descriptors.row(order[i]).copyTo(kept_desc.row(static_cast<int>(i)));
    }
    cv_keypoints.swap(kept);
    descriptors = kept_desc;
  }

  FeatureSet set;
  set.kind = options_.detector;
  set.descriptors = descriptors;
  set.keypoints.reserve(cv_keypoints.size());
  for (const cv::KeyPoint& k : cv_keypoints) {
    Keypoint kp;
    kp.priority = set.keypoints.size() >= primary;
    kp.pixel = {k.pt.x, k.pt.y};
    kp.size = k.size;
    kp.angle = k.angle;
    kp.response = k.response;
    kp.octave = k.octave;
    float z = 0.0F;
    if (!depth.empty() && DepthAt(depth, valid, k.pt, &z)) {
      kp.has_depth = true;
      kp.point_camera = camera.Backproject(k.pt.x, k.pt.y, z);
    }
    set.keypoints.push_back(kp);
  }
  return set;
}

cv::Mat IntensityImage(const Frame& frame) {
  if (frame.image.empty()) throw InputError("frame " + frame.source + ": no image");
  cv::Mat grey;
  if (frame.image.type() == CV_8UC1) return frame.image;
  if (frame.image.type() == CV_8UC3) {
    cv::cvtColor(frame.image, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }
  throw InputError("frame " + frame.source + ": the image must be CV_8UC1 or CV_8UC3");
}

cv::Mat DepthToGrey(const cv::Mat& depth, const cv::Mat& valid, float min_depth_m,
                    float max_depth_m) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw InputError("depth grey image: depth must be a non-empty CV_32FC1 image");
  if (!valid.empty() && (valid.size() != depth.size() || valid.type() != CV_8UC1))
    throw InputError("depth grey image: the validity mask must be CV_8UC1 of the depth's size");
  auto is_valid = [&](int r, int c, float d) {
    return d > 0.0F && std::isfinite(d) && (valid.empty() || valid.at<unsigned char>(r, c) != 0);
  };
  float lo = min_depth_m;
  float hi = max_depth_m;
  if (!(lo < hi)) {
    lo = 1e30F;
    hi = 0.0F;
    for (int r = 0; r < depth.rows; ++r)
      for (int c = 0; c < depth.cols; ++c) {
        const float d = depth.at<float>(r, c);
        if (!is_valid(r, c, d)) continue;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
  }
  cv::Mat grey(depth.size(), CV_8UC1, cv::Scalar(0));
  if (!(lo < hi)) return grey;
  const float scale = 254.0F / (hi - lo);
  for (int r = 0; r < depth.rows; ++r) {
    const float* d = depth.ptr<float>(r);
    unsigned char* g = grey.ptr<unsigned char>(r);
    for (int c = 0; c < depth.cols; ++c) {
      if (!is_valid(r, c, d[c]) || d[c] < lo || d[c] > hi) continue;
      g[c] = static_cast<unsigned char>(1 + std::lround((d[c] - lo) * scale));
    }
  }
  return grey;
}

}  // namespace cairn
