#include "depth_regions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace cairn::clusters {
namespace {

float StepLimit(const DepthRegionOptions& o, float z) { return o.step_m + o.step_per_m2 * z * z; }

// Small holes: components of `mask` (connectivity 4 or 8) of at most max_area pixels, set to 255 in
// `filled`.
void FillSmall(const cv::Mat& mask, int connectivity, double max_area, cv::Mat& filled) {
  if (max_area <= 0.0) return;
  cv::Mat labels, stats, centroids;
  const int n =
      cv::connectedComponentsWithStats(mask, labels, stats, centroids, connectivity, CV_32S);
  std::vector<unsigned char> small(static_cast<std::size_t>(n), 0);
  for (int l = 1; l < n; ++l)
    small[static_cast<std::size_t>(l)] = stats.at<int>(l, cv::CC_STAT_AREA) <= max_area;
  for (int v = 0; v < labels.rows; ++v) {
    const int* label = labels.ptr<int>(v);
    unsigned char* out = filled.ptr<unsigned char>(v);
    for (int u = 0; u < labels.cols; ++u)
      if (small[static_cast<std::size_t>(label[u])] != 0) out[u] = 255;
  }
}

// The components of `open` (4-connected), split where they narrow to less than 2 neck_px + 1
// pixels: the cores that survive an erosion by a disc of radius neck_px (through small holes:
// depth noise closes single pixels, a structured-light sensor leaves dark texture without depth)
// seed the parts, and every open pixel joins the nearest core of its component; a component
// without a core (a thin object) stays whole. Returns the label count (label 0 = not open).
int SplitAtNecks(const cv::Mat& open, const cv::Mat& valid, int neck_px, cv::Mat* labels) {
  const int side = 2 * neck_px + 1;
  cv::Mat whole;
  const int components = cv::connectedComponents(open, whole, 4, CV_32S);
  cv::Mat core = open.clone();
  FillSmall((valid != 0) & (open == 0), 8, 3.0 * side, core);  // closed specks in a surface
  FillSmall(valid == 0, 4, 8.0 * side * side, core);           // holes without depth
  cv::erode(core, core, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(side, side)),
            cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  core &= open;
  cv::Mat core_labels;
  const int cores = cv::connectedComponents(core, core_labels, 4, CV_32S);
  // Each pixel's nearest core pixel (Euclidean, OpenCV labels the zero pixels' components).
  cv::Mat distance, nearest;
  cv::distanceTransform(core == 0, distance, nearest, cv::DIST_L2, cv::DIST_MASK_5,
                        cv::DIST_LABEL_CCOMP);
  double most = 0.0;
  cv::minMaxLoc(nearest, nullptr, &most);
  std::vector<int> core_of_nearest(static_cast<std::size_t>(most) + 1,
                                   0);  // distanceTransform's label -> core
  std::vector<int> component_of_core(static_cast<std::size_t>(cores), 0);
  std::vector<int> cores_in(static_cast<std::size_t>(components), 0);
  for (int v = 0; v < core.rows; ++v)
    for (int u = 0; u < core.cols; ++u) {
      const int c = core_labels.at<int>(v, u);
      if (c == 0) continue;
      int& core_label = core_of_nearest[static_cast<std::size_t>(nearest.at<int>(v, u))];
      if (core_label == 0) core_label = c;  // the first core met (OpenCV may join diagonal cores)
      if (component_of_core[static_cast<std::size_t>(c)] == 0) {
        component_of_core[static_cast<std::size_t>(c)] = whole.at<int>(v, u);
        ++cores_in[static_cast<std::size_t>(whole.at<int>(v, u))];
      }
    }
  // Components without a core keep a label of their own, after the cores'.
  std::vector<int> own_label(static_cast<std::size_t>(components), 0);
  int count = cores;
  for (int w = 1; w < components; ++w)
    if (cores_in[static_cast<std::size_t>(w)] == 0)
      own_label[static_cast<std::size_t>(w)] = count++;
  *labels = cv::Mat(open.size(), CV_32SC1, cv::Scalar(0));
  for (int v = 0; v < open.rows; ++v)
    for (int u = 0; u < open.cols; ++u) {
      const int w = whole.at<int>(v, u);
      if (w == 0) continue;
      if (cores_in[static_cast<std::size_t>(w)] == 0) {
        labels->at<int>(v, u) = own_label[static_cast<std::size_t>(w)];
        continue;
      }
      const int c = core_of_nearest[static_cast<std::size_t>(nearest.at<int>(v, u))];
      // (The nearest core may lie across a boundary, in another component: see below.)
      if (c > 0 && component_of_core[static_cast<std::size_t>(c)] == w) labels->at<int>(v, u) = c;
    }
  // Pixels whose nearest core lies across a boundary (a rim beside a larger region) take the label
  // of a labelled 4-neighbour, which is in their component, until none is left or 2 (2 neck_px + 1)
  // steps have passed.
  const cv::Mat cross = cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3));
  cv::Mat as_float;  // dilate takes no CV_32S; floats hold the labels exactly
  for (int step = 0; step < 2 * side; ++step) {
    const cv::Mat missing = (*labels == 0) & open;
    if (cv::countNonZero(missing) == 0) break;
    labels->convertTo(as_float, CV_32F);
    cv::dilate(as_float, as_float, cross);
    cv::Mat grown;
    as_float.convertTo(grown, CV_32S);
    grown.copyTo(*labels, missing);
  }
  return count;
}

}  // namespace

cv::Mat CreaseStrength(const cv::Mat& depth, const cv::Mat& valid, double sigma_px,
                       bool concave_only) {
  cv::Mat w(depth.size(), CV_32FC1, cv::Scalar(0)), m(depth.size(), CV_32FC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    const unsigned char* ok = valid.ptr<unsigned char>(v);
    float* wv = w.ptr<float>(v);
    float* mv = m.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u)
      if (ok[u] != 0) wv[u] = 1.0F / z[u], mv[u] = 1.0F;
  }
  // Normalised convolution: the mean inverse depth of the valid pixels around each pixel.
  cv::Mat ws, ms;
  cv::GaussianBlur(w, ws, cv::Size(), sigma_px);
  cv::GaussianBlur(m, ms, cv::Size(), sigma_px);
  ws /= cv::max(ms, 1e-3);
  cv::Mat wxx, wxy, wyy;
  cv::Sobel(ws, wxx, CV_32F, 2, 0, 3);
  cv::Sobel(ws, wxy, CV_32F, 1, 1, 3);
  cv::Sobel(ws, wyy, CV_32F, 0, 2, 3);
  cv::Mat strength(depth.size(), CV_32FC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    const unsigned char* ok = valid.ptr<unsigned char>(v);
    const float *a = wxx.ptr<float>(v), *b = wxy.ptr<float>(v), *c = wyy.ptr<float>(v),
                *mv = ms.ptr<float>(v);
    float* out = strength.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u)
      if (ok[u] != 0 && mv[u] > 0.9F) {  // near holes the smoothed inverse depth is not trusted
        if (concave_only) {
          // The larger eigenvalue of [a b; b c]: > 0 where 1/z curves up across some direction, a
          // valley seen from the camera (DepthRegionOptions::crease_concave_only).
          const float half_difference = 0.5F * (a[u] - c[u]);
          const float largest =
              0.5F * (a[u] + c[u]) + std::sqrt(half_difference * half_difference + b[u] * b[u]);
          out[u] = std::max(largest, 0.0F) * z[u];
        } else {
          out[u] = std::sqrt(a[u] * a[u] + 2.0F * b[u] * b[u] + c[u] * c[u]) * z[u];
        }
      }
  }
  return strength;
}

DepthRegions SegmentDepthRegions(const cv::Mat& depth, const cv::Mat& valid, const cv::Mat& edges,
                                 const DepthRegionOptions& options) {
  // Open pixels: foreground, off the edges. A depth step between two 4-neighbours closes the
  // farther of the two, so no 4-connected path joins the near surface to the far one there.
  cv::Mat open = valid.clone();
  if (!edges.empty()) open.setTo(0, edges);
  cv::Mat closed(depth.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    const float* z_below = v + 1 < depth.rows ? depth.ptr<float>(v + 1) : nullptr;
    const unsigned char* ok = valid.ptr<unsigned char>(v);
    const unsigned char* ok_below = z_below != nullptr ? valid.ptr<unsigned char>(v + 1) : nullptr;
    for (int u = 0; u < depth.cols; ++u) {
      if (ok[u] == 0) continue;
      if (u + 1 < depth.cols && ok[u + 1] != 0) {
        const float far = std::max(z[u], z[u + 1]);
        if (std::abs(z[u] - z[u + 1]) > StepLimit(options, far))
          closed.at<unsigned char>(v, z[u] > z[u + 1] ? u : u + 1) = 255;
      }
      if (z_below != nullptr && ok_below[u] != 0) {
        const float far = std::max(z[u], z_below[u]);
        if (std::abs(z[u] - z_below[u]) > StepLimit(options, far))
          closed.at<unsigned char>(z[u] > z_below[u] ? v : v + 1, u) = 255;
      }
    }
  }
  open.setTo(0, closed);
  if (options.crease_threshold > 0.0F)
    open.setTo(0, CreaseStrength(depth, valid, options.crease_sigma_px,
                                 options.crease_concave_only) > options.crease_threshold);
  DepthRegions regions;
  const int n = options.neck_px > 0 ? SplitAtNecks(open, valid, options.neck_px, &regions.labels)
                                    : cv::connectedComponents(open, regions.labels, 4, CV_32S);
  std::vector<int> area(static_cast<std::size_t>(n), 0);
  for (int v = 0; v < regions.labels.rows; ++v) {
    const int* label = regions.labels.ptr<int>(v);
    for (int u = 0; u < regions.labels.cols; ++u) ++area[static_cast<std::size_t>(label[u])];
  }
  // Relabel: drop the specks, number the rest 1..count.
  std::vector<int> relabel(static_cast<std::size_t>(n), 0);
  for (int l = 1; l < n; ++l)
    if (area[static_cast<std::size_t>(l)] >= options.min_area_px)
      relabel[static_cast<std::size_t>(l)] = ++regions.count;
  for (int v = 0; v < regions.labels.rows; ++v) {
    int* label = regions.labels.ptr<int>(v);
    for (int u = 0; u < regions.labels.cols; ++u)
      label[u] = relabel[static_cast<std::size_t>(label[u])];
  }
  return regions;
}

int RegionAt(const DepthRegions& regions, const cv::Mat& depth, const Eigen::Vector2f& pixel,
             float z, int radius_px) {
  const int u0 = static_cast<int>(std::lround(pixel.x())),
            v0 = static_cast<int>(std::lround(pixel.y()));
  const cv::Mat& labels = regions.labels;
  if (u0 < 0 || v0 < 0 || u0 >= labels.cols || v0 >= labels.rows) return 0;
  if (labels.at<int>(v0, u0) > 0) return labels.at<int>(v0, u0);
  int best = 0;
  float best_difference = std::numeric_limits<float>::infinity();
  for (int v = std::max(0, v0 - radius_px); v <= std::min(labels.rows - 1, v0 + radius_px); ++v)
    for (int u = std::max(0, u0 - radius_px); u <= std::min(labels.cols - 1, u0 + radius_px); ++u) {
      const int label = labels.at<int>(v, u);
      if (label == 0) continue;
      const float difference = std::abs(depth.at<float>(v, u) - z);
      if (difference < best_difference) best_difference = difference, best = label;
    }
  return best;
}

}  // namespace cairn::clusters
