#pragma once
// Distance-signature (dSig) range-only registration (seed 001 Sect. III), for dark or textureless
// scenes: a uniform keypoint grid on the range image downsampled by 8, a window of width
// w2D = f * w3D / d around each keypoint, the 64-bin signature (equal-count bins, bin means) of the
// distances to the neighbours within a radius, EMD = the L1 distance between signatures, greedy
// lowest-EMD matching, three-point RANSAC and ICP on the downsampled clouds.
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cairn/frontend/camera.h"
#include "cairn/frontend/cluster_matching.h"

namespace cairn {

struct DsigOptions {
  int downsample = 8;        // range image reduced by this factor, >= 1 (seed 001)
  int grid_stride = 2;       // keypoints every n-th pixel of the downsampled image, >= 1
  double radius_m = 0.8;     // sphere of interest, metres, > 0 (seed 001: 80 cm)
  int bins = 64;             // signature length, >= 1 (seed 001: 64)
  int min_neighbours = 64;   // fewer neighbours in the sphere: no descriptor
  float min_depth_m = 0.3F;  // depths outside [min_depth_m, max_depth_m] (metres) are not used
  float max_depth_m = 6.0F;
  int candidates = 4;       // nearest signatures considered per keypoint by the greedy pass, >= 1
  double max_emd_m = 0.03;  // metres: matches of larger EMD (mean |difference| per bin) dropped
};

struct DsigFeatures {
  std::vector<Eigen::Vector3d> points;  // keypoints in the camera frame, metres
  std::vector<Eigen::Vector2f> pixels;  // full-resolution pixel of each keypoint
  cv::Mat signatures;  // CV_32F, one row of `bins` sorted-distance means per keypoint
  std::vector<Eigen::Vector3d> cloud;  // every valid downsampled pixel, camera frame, m (for ICP)
};

/// Throws InputError for an empty or non-CV_32FC1 depth, or a mask of another size.
DsigFeatures ComputeDsig(const cv::Mat& depth, const cv::Mat& valid, const PinholeCamera& camera,
                         const DsigOptions& options = {});

/// The signature of one point from its neighbours (the distances are sorted into equal-count bins);
/// empty when fewer than max(bins, min_neighbours) neighbours are within the radius.
std::vector<float> DistanceSignature(const Eigen::Vector3d& keypoint,
                                     const std::vector<Eigen::Vector3d>& neighbours,
                                     const DsigOptions& options = {});

/// EMD between two signatures: the mean absolute difference per bin (metres).
double SignatureEmd(const float* a, const float* b, int bins);

/// The kd-tree (L1, OpenCV FLANN) over one view's signatures, built on construction: build it once
/// for a view that many others are matched against (the odometry's keyframe). Shares the
/// signatures' data with the DsigFeatures (cv::Mat reference counting). Movable, not copyable; the
/// const interface may be used from several threads only if FLANN's search is (it is for k-d
/// trees).
class DsigIndex {
 public:
  explicit DsigIndex(const DsigFeatures& features);
  DsigIndex(DsigIndex&&) noexcept;
  DsigIndex& operator=(DsigIndex&&) noexcept;
  ~DsigIndex();

  int size() const;  // signatures indexed
  int bins() const;  // signature length (0 when empty)
  /// The `k` nearest signatures (L1) of each row of `queries`: CV_32S indices (-1 = none) and
  /// CV_32F L1 distances, one row per query.
  void Nearest(const cv::Mat& queries, int k, cv::Mat* indices, cv::Mat* distances) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Greedy lowest-EMD matching: candidates from a kd-tree over the signatures of b (L1, OpenCV
/// FLANN), then pairs assigned in order of increasing EMD, each keypoint at most once.
std::vector<KeypointMatch> MatchDsig(const DsigFeatures& a, const DsigIndex& b,
                                     const DsigOptions& options = {});

/// As above with an index of b built for this call only (DsigIndex(b)).
std::vector<KeypointMatch> MatchDsig(const DsigFeatures& a, const DsigFeatures& b,
                                     const DsigOptions& options = {});

}  // namespace cairn
