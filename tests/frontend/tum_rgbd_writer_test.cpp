#include "cairn/frontend/tum_rgbd_writer.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cairn/frontend/tum_rgbd_source.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(DepthToTum16, RoundsToFiveThousandthsAndZeroesWhatHasNoDepth) {
  cv::Mat depth(1, 6, CV_32FC1);
  depth.at<float>(0, 0) = 1.0f;                                     // 5000
  depth.at<float>(0, 1) = 0.00011f;                                 // 0.55 -> 1
  depth.at<float>(0, 2) = 0.0f;                                     // no depth
  depth.at<float>(0, 3) = std::numeric_limits<float>::quiet_NaN();  // no depth
  depth.at<float>(0, 4) = 20.0f;                                    // clipped to 65535
  depth.at<float>(0, 5) = 2.0f;                                     // masked out below
  cv::Mat valid(1, 6, CV_8UC1, cv::Scalar(255));
  valid.at<unsigned char>(0, 5) = 0;
  const cv::Mat out = DepthToTum16(depth, valid);
  ASSERT_EQ(out.type(), CV_16UC1);
  EXPECT_EQ(out.at<std::uint16_t>(0, 0), 5000);
  EXPECT_EQ(out.at<std::uint16_t>(0, 1), 1);
  EXPECT_EQ(out.at<std::uint16_t>(0, 2), 0);
  EXPECT_EQ(out.at<std::uint16_t>(0, 3), 0);
  EXPECT_EQ(out.at<std::uint16_t>(0, 4), 65535);
  EXPECT_EQ(out.at<std::uint16_t>(0, 5), 0);
  EXPECT_EQ(DepthToTum16(depth).at<std::uint16_t>(0, 5), 10000);  // no mask: every pixel counts
}

// What the writer writes, TumRgbdSource reads back: the same stamps, images and depth within
// half a depth unit (0.1 mm).
TEST(TumRgbdWriter, FolderReadsBackThroughTumRgbdSource) {
  const fs::path dir = fs::path(::testing::TempDir()) / "cairn_tum_rgbd_writer_test";
  fs::remove_all(dir);
  cv::Mat grey(480, 640, CV_8UC1);  // the ros-default camera's size
  cv::randu(grey, 0, 255);
  cv::Mat depth(480, 640, CV_32FC1);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) depth.at<float>(v, u) = 0.5f + 0.0005f * u + 0.0003f * v;
  depth.at<float>(3, 4) = 0.0f;
  {
    TumRgbdWriterOptions options;
    options.rgb_header = "# test colour\n";
    TumRgbdWriter writer(dir.string(), options);
    writer.Add("1.000000", grey, depth);
    writer.Add("1.033333", grey, depth);
    writer.Close();
  }
  EXPECT_EQ(ReadText(dir / "rgb.txt"),
            "# test colour\n# timestamp filename\n1.000000 rgb/1.000000.png\n"
            "1.033333 rgb/1.033333.png\n");
  EXPECT_EQ(ReadText(dir / "associations.txt"),
            "1.000000 rgb/1.000000.png 1.000000 depth/1.000000.png\n"
            "1.033333 rgb/1.033333.png 1.033333 depth/1.033333.png\n");

  TumRgbdOptions read;
  read.intrinsics = "ros-default";
  TumRgbdSource source(dir.string(), read);
  ASSERT_EQ(source.Size(), 2u);
  const Frame frame = source.Load(1);
  EXPECT_DOUBLE_EQ(frame.timestamp, 1.033333);
  ASSERT_EQ(frame.depth.size(), depth.size());
  double largest = 0.0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      if (v == 3 && u == 4) continue;
      largest = std::max(largest, std::abs(static_cast<double>(frame.depth.at<float>(v, u)) -
                                           depth.at<float>(v, u)));
    }
  EXPECT_LE(largest, 0.5 / kTumDepthUnitsPerMetre + 1e-7);
  EXPECT_FALSE(frame.depth.at<float>(3, 4) > 0.0f);
  fs::remove_all(dir);
}

TEST(TumRgbdWriter, UnwritableFolderIsAnInputErrorNamingIt) {
  const fs::path file = fs::path(::testing::TempDir()) / "cairn_tum_rgbd_writer_not_a_folder";
  std::ofstream(file) << "x";
  try {
    TumRgbdWriter writer((file / "sub").string());
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("cairn_tum_rgbd_writer_not_a_folder"), std::string::npos)
        << e.what();
  }
  fs::remove(file);
}

}  // namespace
}  // namespace cairn
