#include "cairn/loop_closure/place.h"

#include "cairn/graph/error.h"

namespace cairn {

std::vector<Eigen::Vector3d> SampleDepthCloud(const Frame& frame, int stride) {
  if (stride < 1) throw InputError("SampleDepthCloud: stride must be >= 1");
  std::vector<Eigen::Vector3d> cloud;
  if (frame.depth.empty()) return cloud;
  const cv::Mat valid = frame.ValidMask();
  for (int v = stride / 2; v < frame.depth.rows; v += stride)
    for (int u = stride / 2; u < frame.depth.cols; u += stride)
      if (valid.at<unsigned char>(v, u))
        cloud.push_back(frame.camera.Backproject(u, v, frame.depth.at<float>(v, u)));
  return cloud;
}

}  // namespace cairn
