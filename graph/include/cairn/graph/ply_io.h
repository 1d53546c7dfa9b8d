#pragma once
// Coloured point clouds in the PLY format (Stanford polygon files), as MeshLab, CloudCompare,
// Open3D and PCL read them. Cairn writes and reads one layout only:
//
//   ply
//   format binary_little_endian 1.0        (or: format ascii 1.0)
//   comment <free text>                    (any number)
//   element vertex N
//   property float x                       metres, in the cloud's frame (a map: the world frame)
//   property float y
//   property float z
//   property uchar red                     0-255, sRGB
//   property uchar green
//   property uchar blue
//   end_header
//
// followed by N vertices: 15 bytes each (three little-endian IEEE floats, three bytes) in the
// binary format, one "x y z r g b" line each in ASCII. No faces.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cairn {

struct ColouredPoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // metres
  std::array<std::uint8_t, 3> rgb{};                   // red, green, blue
};

using ColouredCloud = std::vector<ColouredPoint>;

enum class PlyFormat { kBinaryLittleEndian, kAscii };

// Writes `cloud` to `path` (overwritten). `comments` become "comment" header lines (line breaks in
// them are replaced by spaces). Throws InputError naming the file if it cannot be written or a
// coordinate is not finite (PLY readers disagree about NaN).
void WritePly(const std::string& path, const ColouredCloud& cloud,
              PlyFormat format = PlyFormat::kBinaryLittleEndian,
              const std::vector<std::string>& comments = {});

// Reads a file of the layout above (either format). Throws InputError / ParseError naming the
// file for anything else: another format or property list, a truncated body, bad numbers.
ColouredCloud ReadPly(const std::string& path);

}  // namespace cairn
