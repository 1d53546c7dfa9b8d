// Over 400 lines: the TUM lists, association and loading share the list parsers.
#include "cairn/frontend/tum_rgbd_source.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cairn/graph/error.h"
#include "cairn/graph/timestamp_association.h"

namespace cairn {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> SplitFields(std::string line) {
  for (char& ch : line)
    if (ch == ',' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f') ch = ' ';
  std::istringstream ss(line);
  std::vector<std::string> fields;
  for (std::string f; ss >> f;) fields.push_back(f);
  return fields;
}

bool ParseDouble(const std::string& s, double* value) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  // Reject hex / inf / nan spellings that strtod accepts.
  for (char ch : s)
    if (!(std::isdigit(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+' ||
          ch == 'e' || ch == 'E'))
      return false;
  *value = v;
  return true;
}

bool IsComment(const std::vector<std::string>& fields) {
  return fields.empty() || fields[0][0] == '#';
}

std::string TypeName(int type) {
  const int depth = CV_MAT_DEPTH(type);
  static const char* names[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
  return std::string(depth >= 0 && depth < 8 ? names[depth] : "?") + "C" +
         std::to_string(CV_MAT_CN(type));
}

cv::Mat ReadImage(const fs::path& path, int flags, const char* what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string() + ": missing " + what + " image");
  if (!fs::is_regular_file(path, ec))
    throw InputError(path.string() + ": " + what + " image is not a regular file");
  cv::Mat image;
  try {
    image = cv::imread(path.string(), flags);
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": unreadable " + what + " image (" + e.what() + ")");
  }
  if (image.empty())
    throw InputError(path.string() + ": unreadable " + what +
                     " image (not a decodable image file)");
  return image;
}

std::string SizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

// "fr1".."fr3" if `text` names a freiburg sequence, else "".
std::string FreiburgIn(const std::string& text, std::string* why) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  for (char n : {'1', '2', '3'}) {
    const std::string key = std::string("freiburg") + n;
    if (lower.find(key) != std::string::npos) {
      *why = "'" + key + "'";
      return std::string("fr") + n;
    }
  }
  // An "frN" token delimited by non-alphanumerics ("tum_fr1_xyz").
  for (char n : {'1', '2', '3'}) {
    const std::string key = std::string("fr") + n;
    for (std::size_t pos = lower.find(key); pos != std::string::npos;
         pos = lower.find(key, pos + 1)) {
      const bool left = pos == 0 || !std::isalnum(static_cast<unsigned char>(lower[pos - 1]));
      const std::size_t after = pos + key.size();
      const bool right =
          after >= lower.size() || !std::isalnum(static_cast<unsigned char>(lower[after]));
      if (left && right) {
        *why = "token '" + key + "'";
        return key;
      }
    }
  }
  return "";
}

std::string FileHeaderComment(const fs::path& list) {
  std::ifstream in(list);
  std::string header;
  for (std::string line; std::getline(in, line);) {
    const auto fields = SplitFields(line);
    if (fields.empty()) continue;
    if (fields[0][0] != '#') break;
    header += line + "\n";
  }
  return header;
}

}  // namespace

std::vector<std::pair<double, std::string>> ReadTumFileList(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open timestamp list");
  std::vector<std::pair<double, std::string>> entries;
  int line_number = 0;
  int previous_line = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const auto fields = SplitFields(line);
    if (IsComment(fields)) continue;
    if (fields.size() != 2)
      throw ParseError(
          path, line_number,
          "expected 'timestamp filename', got " + std::to_string(fields.size()) + " field(s)");
    double stamp = 0.0;
    if (!ParseDouble(fields[0], &stamp))
      throw ParseError(path, line_number, "bad timestamp '" + fields[0] + "'");
    if (!entries.empty() && !(stamp > entries.back().first)) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "timestamps not sorted: " << stamp << " is not after " << entries.back().first
          << " (line " << previous_line << ")";
      throw ParseError(path, line_number, msg.str());
    }
    entries.emplace_back(stamp, fields[1]);
    previous_line = line_number;
  }
  if (in.bad()) throw InputError(path + ": read error");
  if (entries.empty()) throw InputError(path + ": empty timestamp list (no entries)");
  return entries;
}

namespace {

std::vector<TumRgbdEntry> ReadAssociations(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open associations file");
  std::vector<TumRgbdEntry> entries;
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const auto fields = SplitFields(line);
    if (IsComment(fields)) continue;
    if (fields.size() != 4)
      throw ParseError(path, line_number,
                       "expected 'rgb_timestamp rgb_file depth_timestamp depth_file', got " +
                           std::to_string(fields.size()) + " field(s)");
    TumRgbdEntry e;
    if (!ParseDouble(fields[0], &e.rgb_timestamp))
      throw ParseError(path, line_number, "bad rgb timestamp '" + fields[0] + "'");
    if (!ParseDouble(fields[2], &e.depth_timestamp))
      throw ParseError(path, line_number, "bad depth timestamp '" + fields[2] + "'");
    e.rgb_file = fields[1];
    e.depth_file = fields[3];
    if (!entries.empty() && !(e.rgb_timestamp > entries.back().rgb_timestamp))
      throw ParseError(path, line_number,
                       "rgb timestamps not sorted (not after the previous pair)");
    entries.push_back(std::move(e));
  }
  if (in.bad()) throw InputError(path + ": read error");
  if (entries.empty()) throw InputError(path + ": empty associations file (no pairs)");
  return entries;
}

Trajectory StampsAsTrajectory(const std::vector<std::pair<double, std::string>>& list) {
  Trajectory t;
  t.reserve(list.size());
  for (const auto& [stamp, file] : list) t.push_back(StampedPose{stamp, Pose3::Identity()});
  return t;
}

}  // namespace

TumRgbdSource::TumRgbdSource(const std::string& folder, const TumRgbdOptions& options)
    : folder_(folder), options_(options) {
  const fs::path dir(folder);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(folder + ": not a directory (TUM RGB-D folder)");
  if (!(options.max_difference > 0.0))
    throw InputError(folder + ": max_difference must be positive");

  // --- Calibration.
  const fs::path folder_camera = dir / "camera.json";
  const bool has_folder_camera = fs::exists(folder_camera, ec);
  std::optional<double> file_depth_scale;
  auto read_camera_file = [&](const fs::path& path) {
    SensorDescription s;
    camera_ = ReadCameraJson(path.string(), &s);
    file_depth_scale = s.depth_scale;
    sensor_ = s;
  };
  if (!options.intrinsics.empty()) {
    if (auto preset = PinholeCamera::TumPreset(options.intrinsics)) {
      camera_ = *preset;
      intrinsics_source_ = options.intrinsics + " (requested)";
    } else {
      if (!fs::exists(options.intrinsics, ec))
        throw InputError(options.intrinsics +
                         ": intrinsics is neither a preset (fr1, fr2, fr3, ros-default) nor an "
                         "existing camera file");
      read_camera_file(options.intrinsics);
      intrinsics_source_ = "camera file (" + options.intrinsics + ")";
    }
  } else if (has_folder_camera) {
    read_camera_file(folder_camera);
    intrinsics_source_ = "camera.json (" + folder_camera.string() + ")";
  } else {
    std::string why;
    fs::path absolute = fs::absolute(dir, ec).lexically_normal();
    if (absolute.filename().empty()) absolute = absolute.parent_path();  // "seq/"
    std::string preset = FreiburgIn(absolute.filename().string(), &why);
    std::string where = "the folder name";
    if (preset.empty() && fs::exists(dir / "rgb.txt", ec)) {
      preset = FreiburgIn(FileHeaderComment(dir / "rgb.txt"), &why);
      where = "the rgb.txt header";
    }
    if (!preset.empty()) {
      camera_ = *PinholeCamera::TumPreset(preset);
      intrinsics_source_ = preset + " (guessed from " + why + " in " + where + ")";
    } else {
      camera_ = *PinholeCamera::TumPreset("ros-default");
      intrinsics_source_ = "ros-default (default: no camera.json, no freiburg name)";
    }
  }
  std::string why;
  if (!camera_.IsValid(&why)) throw InputError(intrinsics_source_ + ": bad calibration: " + why);
  if (!file_depth_scale && has_folder_camera) {
    // A preset was requested, but the folder's camera.json still states the depth scale.
    SensorDescription s;
    ReadCameraJson(folder_camera.string(), &s);
    file_depth_scale = s.depth_scale;
  }
  if (options.depth_scale > 0.0) {
    depth_scale_ = options.depth_scale;
  } else if (file_depth_scale) {
    depth_scale_ = *file_depth_scale;
  } else {
    depth_scale_ = 5000.0;
  }
  if (!std::isfinite(depth_scale_)) throw InputError(folder + ": depth_scale must be finite");

  // --- Pairs.
  const fs::path assoc = dir / "associations.txt";
  if (options.use_associations_file && fs::exists(assoc, ec)) {
    entries_ = ReadAssociations(assoc.string());
    used_associations_file_ = true;
  } else {
    const auto rgb = ReadTumFileList((dir / "rgb.txt").string());
    const auto depth = ReadTumFileList((dir / "depth.txt").string());
    const auto matches = AssociateByTimestamp(StampsAsTrajectory(rgb), StampsAsTrajectory(depth),
                                              options.max_difference);
    entries_.reserve(matches.size());
    for (const auto& [i, j] : matches) {
      TumRgbdEntry e;
      e.rgb_timestamp = rgb[i].first;
      e.rgb_file = rgb[i].second;
      e.depth_timestamp = depth[j].first;
      e.depth_file = depth[j].second;
      entries_.push_back(std::move(e));
    }
    if (entries_.empty())
      throw InputError(folder + ": no rgb/depth pairs within " +
                       std::to_string(options.max_difference) + " s (rgb.txt, depth.txt)");
  }

  // --- Ground truth.
  const fs::path gt = dir / "groundtruth.txt";
  if (options.attach_ground_truth && fs::exists(gt, ec)) {
    TumReadOptions read;
    read.duplicates = DuplicateTimestamps::kKeepLast;
    const Trajectory truth = ReadTumTrajectory(gt.string(), read);
    has_ground_truth_ = true;
    for (auto& e : entries_) {
      const double t = e.rgb_timestamp;
      auto it = std::lower_bound(truth.begin(), truth.end(), t,
                                 [](const StampedPose& p, double s) { return p.timestamp < s; });
      const StampedPose* best = nullptr;
      if (it != truth.end()) best = &*it;
      if (it != truth.begin()) {
        const StampedPose* prev = &*(it - 1);
        if (!best || std::abs(prev->timestamp - t) <= std::abs(best->timestamp - t)) best = prev;
      }
      if (best && std::abs(best->timestamp - t) <= options.ground_truth_max_difference)
        e.T_world_camera_truth = best->T_world_body;
    }
  }
}

std::optional<Frame> TumRgbdSource::Next() {
  last_truth_.reset();
  if (next_ >= entries_.size()) return std::nullopt;
  FrameTruth truth;
  Frame frame = Load(next_++, &truth);
  if (truth.T_world_camera || !truth.depth.empty() || !truth.object_ids.empty() ||
      !truth.face_ids.empty())
    last_truth_ = std::move(truth);
  return frame;
}

Frame TumRgbdSource::Load(std::size_t index, FrameTruth* truth) const {
  if (index >= entries_.size())
    throw InputError(folder_ + ": frame index " + std::to_string(index) + " out of range (" +
                     std::to_string(entries_.size()) + " pairs)");
  const TumRgbdEntry& e = entries_[index];
  const fs::path dir(folder_);
  const fs::path rgb_path = dir / e.rgb_file;
  const fs::path depth_path = dir / e.depth_file;

  Frame f;
  f.timestamp = e.rgb_timestamp;
  f.depth_time_offset_s = e.depth_timestamp - e.rgb_timestamp;
  f.camera = camera_;
  f.source = rgb_path.string();
  FrameTruth loaded_truth;
  loaded_truth.T_world_camera = e.T_world_camera_truth;

  cv::Mat rgb = ReadImage(rgb_path, cv::IMREAD_UNCHANGED, "colour");
  if (rgb.depth() != CV_8U) {
    throw InputError(rgb_path.string() + ": colour image must be 8-bit (got " +
                     TypeName(rgb.type()) + ")");
  }
  if (rgb.channels() == 1) {
    cv::cvtColor(rgb, f.image, cv::COLOR_GRAY2BGR);
  } else if (rgb.channels() == 4) {
    cv::cvtColor(rgb, f.image, cv::COLOR_BGRA2BGR);
  } else if (rgb.channels() == 3) {
    f.image = rgb;
  } else {
    throw InputError(rgb_path.string() + ": colour image has " + std::to_string(rgb.channels()) +
                     " channels");
  }

  const cv::Mat raw = ReadImage(depth_path, cv::IMREAD_UNCHANGED, "depth");
  if (raw.type() != CV_16UC1) {
    throw InputError(depth_path.string() + ": depth image must be 16-bit single-channel (got " +
                     (raw.depth() == CV_8U ? std::string("an 8-bit image, ") : std::string()) +
                     TypeName(raw.type()) + ")");
  }
  if (raw.size() != f.image.size())
    throw InputError(depth_path.string() + ": depth size " + SizeText(raw) +
                     " differs from the colour image's " + SizeText(f.image) + " (" +
                     rgb_path.string() + ")");
  if (raw.cols != camera_.width || raw.rows != camera_.height)
    throw InputError(depth_path.string() + ": image size " + SizeText(raw) +
                     " differs from the camera's " + std::to_string(camera_.width) + "x" +
                     std::to_string(camera_.height) + " (" + intrinsics_source_ + ")");
  raw.convertTo(f.depth, CV_32F, 1.0 / depth_scale_);

  if (options_.load_synthetic_extras) {
    const std::string stem = fs::path(e.depth_file).stem().string();
    std::error_code ec;
    auto extra = [&](const char* sub, const char* what) -> cv::Mat {
      const fs::path p = dir / sub / (stem + ".tiff");
      if (!fs::exists(p, ec)) return {};
      cv::Mat m = ReadImage(p, cv::IMREAD_UNCHANGED, what);
      if (m.channels() != 1)
        throw InputError(p.string() + ": " + what + " image must be single-channel (got " +
                         TypeName(m.type()) + ")");
      if (m.size() != f.depth.size())
        throw InputError(p.string() + ": " + what + " size " + SizeText(m) +
                         " differs from the depth image's " + SizeText(f.depth));
      return m;
    };
    if (cv::Mat m = extra("depth_gt", "ground-truth depth"); !m.empty()) {
      if (m.type() != CV_32FC1)
        throw InputError((dir / "depth_gt" / (stem + ".tiff")).string() +
                         ": ground-truth depth must be 32-bit float metres (got " +
                         TypeName(m.type()) + ")");
      loaded_truth.depth = m;
    }
    auto ids = [&](const char* sub, const char* what) -> cv::Mat {
      cv::Mat m = extra(sub, what);
      if (m.empty()) return m;
      if (m.depth() == CV_32F || m.depth() == CV_64F || m.depth() == CV_16F)
        throw InputError((dir / sub / (stem + ".tiff")).string() + ": " + what +
                         " must be an integer image (got " + TypeName(m.type()) + ")");
      if (m.type() != CV_32SC1) m.convertTo(m, CV_32S);
      return m;
    };
    loaded_truth.object_ids = ids("ids", "object id");
    loaded_truth.face_ids = ids("faces", "face id");
    if (cv::Mat m = extra("amplitude", "amplitude"); !m.empty()) m.convertTo(f.amplitude, CV_32F);
  }
  if (truth) *truth = std::move(loaded_truth);
  return f;
}

}  // namespace cairn
