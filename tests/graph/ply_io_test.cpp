// PLY point clouds (graph/ply_io.h): the exact header and bytes of both formats, round trips, and
// errors that name the file.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cairn/graph/error.h"
#include "cairn/graph/ply_io.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path TempFile(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cairn_ply_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream is(path, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

ColouredCloud TwoPoints() {
  ColouredCloud cloud(2);
  cloud[0].position = {1.0f, -2.5f, 0.125f};
  cloud[0].rgb = {255, 0, 7};
  cloud[1].position = {0.1f, 3e-7f, -1e6f};
  cloud[1].rgb = {1, 128, 254};
  return cloud;
}

constexpr const char* kHeaderTail =
    "element vertex 2\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "end_header\n";

TEST(PlyIo, BinaryHeaderAndBytesAreExact) {
  const fs::path path = TempFile("binary.ply");
  WritePly(path.string(), TwoPoints(), PlyFormat::kBinaryLittleEndian, {"made by\na test"});
  const std::string bytes = ReadBytes(path);
  const std::string header =
      std::string("ply\nformat binary_little_endian 1.0\ncomment made by a test\n") + kHeaderTail;
  ASSERT_EQ(bytes.size(), header.size() + 2 * 15);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  // Vertex 0: 1.0f = 00 00 80 3f, -2.5f = 00 00 20 c0, 0.125f = 00 00 00 3e, then 255 0 7.
  const std::string v0 = bytes.substr(header.size(), 15);
  const unsigned char expected[15] = {0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x20, 0xc0,
                                      0x00, 0x00, 0x00, 0x3e, 255,  0,    7};
  for (int i = 0; i < 15; ++i)
    EXPECT_EQ(static_cast<unsigned char>(v0[i]), expected[i]) << "byte " << i;

  const ColouredCloud back = ReadPly(path.string());
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].position, TwoPoints()[i].position);  // bit for bit
    EXPECT_EQ(back[i].rgb, TwoPoints()[i].rgb);
  }
}

TEST(PlyIo, AsciiRoundTripsFloatsExactly) {
  const fs::path path = TempFile("ascii.ply");
  WritePly(path.string(), TwoPoints(), PlyFormat::kAscii);
  const std::string text = ReadBytes(path);
  EXPECT_EQ(text.rfind(std::string("ply\nformat ascii 1.0\n") + kHeaderTail, 0), 0u);
  EXPECT_THAT(text, HasSubstr("\n1 -2.5 0.125 255 0 7\n"));
  const ColouredCloud back = ReadPly(path.string());
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].position, TwoPoints()[i].position);
    EXPECT_EQ(back[i].rgb, TwoPoints()[i].rgb);
  }
}

TEST(PlyIo, EmptyCloud) {
  const fs::path path = TempFile("empty.ply");
  WritePly(path.string(), {});
  EXPECT_THAT(ReadBytes(path), HasSubstr("element vertex 0\n"));
  EXPECT_TRUE(ReadPly(path.string()).empty());
}

TEST(PlyIo, ErrorsNameTheFile) {
  ColouredCloud bad = TwoPoints();
  bad[1].position.x() = std::numeric_limits<float>::quiet_NaN();
  const fs::path path = TempFile("nan.ply");
  try {
    WritePly(path.string(), bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
    EXPECT_THAT(e.what(), HasSubstr("point 1"));
  }
  EXPECT_THROW(WritePly("/nonexistent-dir/x.ply", TwoPoints()), InputError);

  const fs::path truncated = TempFile("truncated.ply");
  WritePly(truncated.string(), TwoPoints());
  fs::resize_file(truncated, fs::file_size(truncated) - 3);
  try {
    ReadPly(truncated.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(truncated.string()));
    EXPECT_THAT(e.what(), HasSubstr("truncated"));
  }
  const fs::path other = TempFile("other.ply");
  std::ofstream(other) << "ply\nformat binary_big_endian 1.0\nelement vertex 0\nend_header\n";
  EXPECT_THROW(ReadPly(other.string()), ParseError);
  EXPECT_THROW(ReadPly(TempFile("missing.ply").string()), InputError);
}

}  // namespace
}  // namespace cairn
