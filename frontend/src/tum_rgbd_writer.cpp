#include "cairn/frontend/tum_rgbd_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cairn/graph/checked_output_file.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

ImageFileWriter ImwriteWriter(std::vector<int> parameters) {
  return [parameters](const std::string& path, const cv::Mat& image) {
    if (!cv::imwrite(path, image, parameters)) throw InputError(path + ": cannot write");
  };
}

}  // namespace

struct TumRgbdWriter::Lists {
  CheckedOutputFile rgb, depth, associations;
};

cv::Mat DepthToTum16(const cv::Mat& depth_m, const cv::Mat& valid) {
  cv::Mat out(depth_m.size(), CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* d = depth_m.ptr<float>(v);
    const unsigned char* ok = valid.empty() ? nullptr : valid.ptr<unsigned char>(v);
    std::uint16_t* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const double z = d[u];
      if ((ok && !ok[u]) || !(z > 0.0) || !std::isfinite(z)) continue;
      o[u] = static_cast<std::uint16_t>(std::min(65535.0, std::round(z * kTumDepthUnitsPerMetre)));
    }
  }
  return out;
}

TumRgbdWriter::TumRgbdWriter(const std::string& dir, TumRgbdWriterOptions options)
    : root_((fs::path(dir) / "").string()), options_(std::move(options)) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "rgb", ec);
  fs::create_directories(fs::path(dir) / "depth", ec);
  if (!fs::is_directory(fs::path(dir) / "rgb") || !fs::is_directory(fs::path(dir) / "depth"))
    throw InputError(dir + ": cannot create the output folders");
  if (!options_.write_rgb) options_.write_rgb = ImwriteWriter({});
  if (!options_.write_depth) options_.write_depth = ImwriteWriter({cv::IMWRITE_PNG_COMPRESSION, 1});
  lists_.reset(new Lists{CheckedOutputFile(root_ + "rgb.txt"),
                         CheckedOutputFile(root_ + "depth.txt"),
                         CheckedOutputFile(root_ + "associations.txt")});
  lists_->rgb.stream() << options_.rgb_header << "# timestamp filename\n";
  lists_->depth.stream() << options_.depth_header << "# timestamp filename\n";
}

TumRgbdWriter::~TumRgbdWriter() = default;

void TumRgbdWriter::Add(const std::string& stamp, const cv::Mat& rgb, const cv::Mat& depth_m,
                        const cv::Mat& valid) {
  const std::string rgb_name = "rgb/" + stamp + ".png";
  const std::string depth_name = "depth/" + stamp + ".png";
  options_.write_rgb(root_ + rgb_name, rgb);
  options_.write_depth(root_ + depth_name, DepthToTum16(depth_m, valid));
  lists_->rgb.stream() << stamp << " " << rgb_name << "\n";
  lists_->depth.stream() << stamp << " " << depth_name << "\n";
  lists_->associations.stream() << stamp << " " << rgb_name << " " << stamp << " " << depth_name
                                << "\n";
}

void TumRgbdWriter::Close() {
  lists_->rgb.Close();
  lists_->depth.Close();
  lists_->associations.Close();
}

}  // namespace cairn
