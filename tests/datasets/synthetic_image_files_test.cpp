// The fast PNG/TIFF encoders (synthetic/image_files.h): standard files that OpenCV reads back
// bit for bit, for every supported type, filter and awkward size.
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "cairn/datasets/synthetic/image_files.h"
#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

namespace fs = std::filesystem;

bool Same(const cv::Mat& a, const cv::Mat& b) {
  return !a.empty() && !b.empty() && a.type() == b.type() && a.size() == b.size() &&
         cv::norm(a, b, cv::NORM_INF) == 0.0;
}

// Random, constant, few-valued and smooth images: the cases that exercise literals, long runs
// (matches of 258 bytes, runs across deflate blocks) and one-symbol Huffman codes.
cv::Mat TestImage(int type, int width, int height, int style, std::mt19937& rng) {
  cv::Mat m(height, width, type);
  switch (style) {
    case 0:
      cv::randu(m, 0, CV_MAT_DEPTH(type) == CV_32F ? 5.0 : 256.0);
      break;
    case 1:
      m.setTo(static_cast<double>(rng() % 7));
      break;
    case 2:
      cv::randu(m, 0, 3);
      break;
    default:
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width * m.channels(); ++x) {
          switch (CV_MAT_DEPTH(type)) {
            case CV_8U:
              m.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(x + 3 * y);
              break;
            case CV_16U:
              m.ptr<std::uint16_t>(y)[x] = static_cast<std::uint16_t>(300 * x + y);
              break;
            case CV_32S:
              m.ptr<std::int32_t>(y)[x] = (x / 7) * 1000 - y;
              break;
            default:
              m.ptr<float>(y)[x] = 1.0f + 0.001f * x + 0.01f * y;
              break;
          }
        }
  }
  return m;
}

TEST(SyntheticImageFiles, PngRoundTripsEveryTypeAndFilter) {
  std::mt19937 rng(5);
  const std::vector<PngFilter> filters{PngFilter::kNone, PngFilter::kSub, PngFilter::kUp,
                                       PngFilter::kAverage, PngFilter::kPaeth};
  for (int type : {CV_8UC1, CV_8UC3, CV_16UC1})
    for (const cv::Size size :
         {cv::Size(1, 1), cv::Size(7, 3), cv::Size(160, 120), cv::Size(333, 17)})
      for (int style = 0; style < 4; ++style) {
        const cv::Mat image = TestImage(type, size.width, size.height, style, rng);
        for (PngFilter filter : filters) {
          for (PngContent content : {PngContent::kNoisy, PngContent::kFlat}) {
            const std::vector<std::uint8_t> bytes = EncodePng(image, filter, content);
            EXPECT_TRUE(Same(cv::imdecode(bytes, cv::IMREAD_UNCHANGED), image))
                << "type " << type << " " << size << " style " << style << " filter "
                << static_cast<int>(filter) << " runs " << (content == PngContent::kFlat);
          }
        }
      }
  // A large noisy image: several deflate blocks.
  cv::Mat noise(900, 1300, CV_8UC1);
  cv::randu(noise, 0, 256);
  EXPECT_TRUE(Same(cv::imdecode(EncodePng(noise, PngFilter::kUp), cv::IMREAD_UNCHANGED), noise));
  // A mask: runs make it small.
  cv::Mat mask(480, 640, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(30, 20, 500, 400)).setTo(255);
  const std::vector<std::uint8_t> flat = EncodePng(mask, PngFilter::kUp, PngContent::kFlat);
  EXPECT_TRUE(Same(cv::imdecode(flat, cv::IMREAD_UNCHANGED), mask));
  EXPECT_LT(flat.size(), mask.total() / 100);
}

TEST(SyntheticImageFiles, TiffRoundTripsKeepingTheType) {
  std::mt19937 rng(6);
  for (int type : {CV_8UC1, CV_16UC1, CV_32SC1, CV_32FC1})
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(5, 9), cv::Size(640, 48)})
      for (int style = 0; style < 4; ++style) {
        const cv::Mat image = TestImage(type, size.width, size.height, style, rng);
        EXPECT_TRUE(Same(cv::imdecode(EncodeTiff(image), cv::IMREAD_UNCHANGED), image))
            << "type " << type << " " << size << " style " << style;
      }
  // Ids: mostly long runs of zeros after the predictor; far smaller than the raw 4 bytes per pixel.
  cv::Mat ids(480, 640, CV_32SC1, cv::Scalar(0));
  ids(cv::Rect(100, 50, 300, 200)).setTo(12345);
  ids(cv::Rect(350, 200, 200, 250)).setTo(-7);
  const std::vector<std::uint8_t> bytes = EncodeTiff(ids);
  EXPECT_TRUE(Same(cv::imdecode(bytes, cv::IMREAD_UNCHANGED), ids));
  EXPECT_LT(bytes.size(), ids.total() * 4 / 50);
}

TEST(SyntheticImageFiles, WritesFilesAndRejectsBadInput) {
  const fs::path dir = fs::temp_directory_path() / "cairn_image_files_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  cv::Mat depth(60, 80, CV_32FC1);
  cv::randu(depth, 0.5, 2.0);
  WriteTiff((dir / "d.tiff").string(), depth);
  EXPECT_TRUE(Same(cv::imread((dir / "d.tiff").string(), cv::IMREAD_UNCHANGED), depth));
  cv::Mat color(60, 80, CV_8UC3);
  cv::randu(color, 0, 256);
  WritePng((dir / "c.png").string(), color, PngFilter::kAverage);
  EXPECT_TRUE(Same(cv::imread((dir / "c.png").string(), cv::IMREAD_UNCHANGED),
                   color));  // BGR as cv::imwrite

  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0)), PngFilter::kUp), InputError);
  EXPECT_THROW(EncodeTiff(cv::Mat(4, 4, CV_8UC3, cv::Scalar(0))), InputError);
  EXPECT_THROW(EncodePng(cv::Mat(), PngFilter::kUp), InputError);
  try {
    WritePng((dir / "missing" / "x.png").string(), color, PngFilter::kUp);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.png"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cairn::synthetic
