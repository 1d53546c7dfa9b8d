#include "cairn/graph/ply_io.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

constexpr std::size_t kBinaryVertexBytes = 3 * sizeof(float) + 3;
constexpr const char* kProperties[] = {"float x",   "float y",     "float z",
                                       "uchar red", "uchar green", "uchar blue"};

void PutFloatLe(float value, char* out) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((bits >> (8 * i)) & 0xFFu);
}

float GetFloatLe(const char* in) {
  std::uint32_t bits = 0;
  for (int i = 0; i < 4; ++i)
    bits |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[i])) << (8 * i);
  float value = 0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

std::string OneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

}  // namespace

void WritePly(const std::string& path, const ColouredCloud& cloud, PlyFormat format,
              const std::vector<std::string>& comments) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud[i].position.allFinite())
      throw InputError(path + ": point " + std::to_string(i) + " is not finite");
  }
  std::ofstream os(path, std::ios::binary);
  if (!os) throw InputError("cannot write '" + path + "'");
  os << "ply\nformat " << (format == PlyFormat::kAscii ? "ascii" : "binary_little_endian")
     << " 1.0\n";
  for (const std::string& comment : comments) os << "comment " << OneLine(comment) << "\n";
  os << "element vertex " << cloud.size() << "\n";
  for (const char* property : kProperties) os << "property " << property << "\n";
  os << "end_header\n";
  if (format == PlyFormat::kAscii) {
    os.precision(9);  // round-trips a float
    for (const ColouredPoint& p : cloud) {
      os << p.position.x() << ' ' << p.position.y() << ' ' << p.position.z() << ' ' << int{p.rgb[0]}
         << ' ' << int{p.rgb[1]} << ' ' << int{p.rgb[2]} << '\n';
    }
  } else {
    std::vector<char> body(cloud.size() * kBinaryVertexBytes);
    char* out = body.data();
    for (const ColouredPoint& p : cloud) {
      for (int k = 0; k < 3; ++k) PutFloatLe(p.position[k], out + 4 * k);
      for (int k = 0; k < 3; ++k) out[12 + k] = static_cast<char>(p.rgb[k]);
      out += kBinaryVertexBytes;
    }
    os.write(body.data(), static_cast<std::streamsize>(body.size()));
  }
  os.flush();
  if (!os) throw InputError("error while writing '" + path + "'");
}

ColouredCloud ReadPly(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw InputError("cannot open '" + path + "'");
  std::string line;
  int line_no = 0;
  auto next_line = [&]() -> bool {
    if (!std::getline(is, line)) return false;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line() || line != "ply") throw ParseError(path, 1, "not a PLY file (no 'ply' line)");
  bool ascii = false, have_format = false, have_count = false;
  std::size_t count = 0, property = 0;
  while (true) {
    if (!next_line()) throw ParseError(path, line_no, "header without end_header");
    if (line == "end_header") break;
    std::istringstream fields(line);
    std::string keyword;
    fields >> keyword;
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      std::string name, version;
      fields >> name >> version;
      if (name != "ascii" && name != "binary_little_endian")
        throw ParseError(path, line_no, "unsupported format '" + name + "'");
      ascii = name == "ascii";
      have_format = true;
    } else if (keyword == "element") {
      std::string name;
      long long n = -1;
      fields >> name >> n;
      if (name != "vertex" || have_count || n < 0)
        throw ParseError(path, line_no, "expected one 'element vertex N', not '" + line + "'");
      count = static_cast<std::size_t>(n);
      have_count = true;
    } else if (keyword == "property") {
      std::string rest;
      std::getline(fields >> std::ws, rest);
      if (!have_count || property >= 6 || rest != kProperties[property])
        throw ParseError(path, line_no,
                         "unexpected property '" + rest +
                             "' (expected x y z float, red green "
                             "blue uchar)");
      ++property;
    } else {
      throw ParseError(path, line_no, "unexpected header line '" + line + "'");
    }
  }
  if (!have_format || !have_count || property != 6)
    throw ParseError(path, line_no, "incomplete header (format, vertex count, 6 properties)");

  ColouredCloud cloud(count);
  if (ascii) {
    for (std::size_t i = 0; i < count; ++i) {
      if (!next_line())
        throw ParseError(
            path, line_no,
            "truncated: " + std::to_string(i) + " of " + std::to_string(count) + " vertices");
      std::istringstream fields(line);
      float x, y, z;
      int r, g, b;
      if (!(fields >> x >> y >> z >> r >> g >> b) || r < 0 || r > 255 || g < 0 || g > 255 ||
          b < 0 || b > 255)
        throw ParseError(path, line_no, "malformed vertex '" + line + "'");
      cloud[i].position = {x, y, z};
      cloud[i].rgb = {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                      static_cast<std::uint8_t>(b)};
    }
  } else {
    std::vector<char> body(count * kBinaryVertexBytes);
    is.read(body.data(), static_cast<std::streamsize>(body.size()));
    if (static_cast<std::size_t>(is.gcount()) != body.size())
      throw InputError(path + ": truncated: " + std::to_string(is.gcount()) + " of " +
                       std::to_string(body.size()) + " vertex bytes");
    const char* in = body.data();
    for (ColouredPoint& p : cloud) {
      p.position = {GetFloatLe(in), GetFloatLe(in + 4), GetFloatLe(in + 8)};
      for (int k = 0; k < 3; ++k) p.rgb[k] = static_cast<std::uint8_t>(in[12 + k]);
      in += kBinaryVertexBytes;
    }
  }
  return cloud;
}

}  // namespace cairn
