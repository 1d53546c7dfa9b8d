#include "rgbd_frame.h"

#include <cstring>
#include <string>

#include <opencv2/imgproc.hpp>

#include "cairn/graph/error.h"

namespace cairn::nodes {

Frame FrameFromRecord(const dds::RgbdFrameRecord& record) {
  const std::string name = "rt/cairn/rgbd sample " + std::to_string(record.sequence);
  const int width = static_cast<int>(record.width);
  const int height = static_cast<int>(record.height);
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (width <= 0 || height <= 0) throw InputError(name + ": empty image");

  Frame frame;
  frame.timestamp = record.header.stamp.ToSeconds();
  frame.source = name;
  if (record.colour_encoding == "rgb8" || record.colour_encoding == "bgr8") {
    if (record.colour.size() != 3 * pixels) throw InputError(name + ": colour size mismatch");
    const cv::Mat wrapped(height, width, CV_8UC3, const_cast<std::uint8_t*>(record.colour.data()));
    if (record.colour_encoding == "rgb8") {
      cv::cvtColor(wrapped, frame.image, cv::COLOR_RGB2BGR);
    } else {
      frame.image = wrapped.clone();
    }
  } else if (record.colour_encoding == "mono8") {
    if (record.colour.size() != pixels) throw InputError(name + ": colour size mismatch");
    frame.image =
        cv::Mat(height, width, CV_8UC1, const_cast<std::uint8_t*>(record.colour.data())).clone();
  } else {
    throw InputError(name + ": unknown colour encoding '" + record.colour_encoding + "'");
  }

  if (!(record.depth_scale > 0)) throw InputError(name + ": depth_scale must be positive");
  frame.depth.create(height, width, CV_32FC1);
  auto* depth = frame.depth.ptr<float>(0);  // continuous: just created
  const std::uint8_t* raw = record.depth.data();
  if (record.depth_encoding == "16UC1") {
    if (record.depth.size() != 2 * pixels) throw InputError(name + ": depth size mismatch");
    const float scale = static_cast<float>(1.0 / record.depth_scale);
    for (std::size_t i = 0; i < pixels; ++i) {
      const unsigned value = raw[2 * i] | (static_cast<unsigned>(raw[2 * i + 1]) << 8);
      depth[i] = static_cast<float>(value) * scale;
    }
  } else if (record.depth_encoding == "32FC1") {
    if (record.depth.size() != 4 * pixels) throw InputError(name + ": depth size mismatch");
    const float scale = static_cast<float>(1.0 / record.depth_scale);
    for (std::size_t i = 0; i < pixels; ++i) {
      std::uint32_t bits = 0;
      for (int b = 0; b < 4; ++b) bits |= static_cast<std::uint32_t>(raw[4 * i + b]) << (8 * b);
      float value = 0;
      std::memcpy(&value, &bits, sizeof value);
      depth[i] = value * scale;
    }
  } else {
    throw InputError(name + ": unknown depth encoding '" + record.depth_encoding + "'");
  }

  frame.camera.width = width;
  frame.camera.height = height;
  frame.camera.fx = record.fx;
  frame.camera.fy = record.fy;
  frame.camera.cx = record.cx;
  frame.camera.cy = record.cy;
  return frame;
}

}  // namespace cairn::nodes
