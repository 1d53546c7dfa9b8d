#pragma once
// Writes a folder in the TUM RGB-D layout that TumRgbdSource (tum_rgbd_source.h) reads:
//   rgb/<stamp>.png, depth/<stamp>.png (16-bit, 5000 units per metre, 0 = no depth),
//   rgb.txt, depth.txt, associations.txt ("timestamp filename" lines; colour and depth share
//   each stamp).
// Other files of a folder (groundtruth.txt, camera.json, the synthetic extras) are the caller's.

#include <functional>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace cairn {

// Raw depth units per metre of the depth images this writer produces.
inline constexpr double kTumDepthUnitsPerMetre = 5000.0;

// Depth in metres (CV_32FC1) as a TUM depth image (CV_16UC1): round(depth * 5000), at most 65535;
// 0 where the depth is not finite and positive, or where `valid` (CV_8UC1, optional) is 0.
cv::Mat DepthToTum16(const cv::Mat& depth_m, const cv::Mat& valid = cv::Mat());

// Writes one image file; throws InputError naming the path on failure.
using ImageFileWriter = std::function<void(const std::string& path, const cv::Mat& image)>;

struct TumRgbdWriterOptions {
  // Comment lines ("# ..." each with its newline) at the top of rgb.txt and depth.txt, before the
  // "# timestamp filename" line.
  std::string rgb_header = "# color images\n";
  std::string depth_header = "# depth maps (16-bit PNG, 5000 per metre, 0 = invalid)\n";
  // Encoders of the colour and depth images; empty: cv::imwrite with OpenCV's default PNG settings
  // (colour) and PNG compression level 1 (depth).
  ImageFileWriter write_rgb;
  ImageFileWriter write_depth;
};

class TumRgbdWriter {
 public:
  // Creates dir/rgb and dir/depth (and dir) and opens the three lists. Throws InputError naming
  // the folder or file that cannot be created.
  TumRgbdWriter(const std::string& dir, TumRgbdWriterOptions options = {});
  ~TumRgbdWriter();
  TumRgbdWriter(const TumRgbdWriter&) = delete;
  TumRgbdWriter& operator=(const TumRgbdWriter&) = delete;

  // Writes rgb/<stamp>.png (`rgb` as given: 8-bit grey or BGR) and depth/<stamp>.png
  // (DepthToTum16(depth_m, valid)) and lists both under `stamp` (the timestamp as text, "%.6f").
  void Add(const std::string& stamp, const cv::Mat& rgb, const cv::Mat& depth_m,
           const cv::Mat& valid = cv::Mat());
  // Finishes the lists; throws InputError naming a list that could not be written.
  void Close();

 private:
  struct Lists;
  std::string root_;
  TumRgbdWriterOptions options_;
  std::unique_ptr<Lists> lists_;
};

}  // namespace cairn
