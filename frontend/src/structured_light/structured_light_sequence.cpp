// Fringe sequences on disk: listing, image reading, and the decoding FrameSource.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cairn/frontend/structured_light.h"
#include "cairn/graph/error.h"
#include "cairn/graph/trajectory.h"

namespace cairn {
namespace fs = std::filesystem;

namespace {

bool ParseDouble(const std::string& s, double* out) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) return false;
    *out = v;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

void CheckSorted(std::vector<FringeFrameEntry>& entries, const std::string& where) {
  if (entries.empty()) throw InputError(where + ": no fringe frames listed");
  for (std::size_t i = 1; i < entries.size(); ++i)
    if (!(entries[i].timestamp > entries[i - 1].timestamp))
      throw InputError(where + ": timestamps are not strictly increasing (" + entries[i - 1].stamp +
                       " then " + entries[i].stamp + ")");
}

}  // namespace

std::vector<FringeFrameEntry> ListFringeFrames(const std::string& dir,
                                               std::size_t images_per_frame) {
  if (!fs::is_directory(dir)) throw InputError(dir + ": not a directory");
  std::vector<FringeFrameEntry> entries;
  const fs::path list = fs::path(dir) / "fringe.txt";
  if (fs::exists(list)) {
    std::ifstream in(list);
    if (!in) throw InputError(list.string() + ": cannot open");
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      std::istringstream ss(line);
      std::string stamp, path;
      ss >> stamp;
      FringeFrameEntry e;
      if (!ParseDouble(stamp, &e.timestamp))
        throw ParseError(list.string(), line_no, "timestamp '" + stamp + "' is not a number");
      e.stamp = stamp;
      while (ss >> path) e.paths.push_back((fs::path(dir) / path).string());
      if (e.paths.size() != images_per_frame)
        throw ParseError(list.string(), line_no,
                         "expected " + std::to_string(images_per_frame) +
                             " fringe images (3 per period), got " +
                             std::to_string(e.paths.size()));
      entries.push_back(std::move(e));
    }
    CheckSorted(entries, list.string());
    return entries;
  }
  const fs::path folder = fs::path(dir) / "fringe";
  if (!fs::is_directory(folder))
    throw InputError(dir + ": no fringe sequence (neither fringe.txt nor a fringe/ folder)");
  std::map<std::string, std::map<int, std::string>> by_stamp;
  for (const auto& item : fs::directory_iterator(folder)) {
    if (!item.is_regular_file() || item.path().extension() != ".png") continue;
    const std::string name = item.path().stem().string();
    const auto us = name.rfind('_');
    double t;
    if (us == std::string::npos || !ParseDouble(name.substr(0, us), &t)) continue;
    const std::string k_text = name.substr(us + 1);
    if (k_text.empty() || k_text.find_first_not_of("0123456789") != std::string::npos) continue;
    by_stamp[name.substr(0, us)][std::stoi(k_text)] = item.path().string();
  }
  for (const auto& [stamp, images] : by_stamp) {
    FringeFrameEntry e;
    e.stamp = stamp;
    ParseDouble(stamp, &e.timestamp);
    for (std::size_t k = 0; k < images_per_frame; ++k) {
      auto it = images.find(static_cast<int>(k));
      if (it == images.end())
        throw InputError((folder / (stamp + "_" + std::to_string(k) + ".png")).string() +
                         ": missing fringe image (expected " + std::to_string(images_per_frame) +
                         " per frame)");
      e.paths.push_back(it->second);
    }
    if (images.size() != images_per_frame)
      throw InputError(folder.string() + ": frame " + stamp + " has " +
                       std::to_string(images.size()) + " fringe images, expected " +
                       std::to_string(images_per_frame));
    entries.push_back(std::move(e));
  }
  std::sort(entries.begin(), entries.end(),
            [](const FringeFrameEntry& a, const FringeFrameEntry& b) {
              return a.timestamp < b.timestamp;
            });
  CheckSorted(entries, folder.string());
  return entries;
}

cv::Mat ReadFringeImage(const std::string& path) {
  if (!fs::exists(path)) throw InputError(path + ": fringe image missing");
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError(path + ": cannot read the fringe image");
  if (image.channels() == 3 || image.channels() == 4) {
    cv::Mat grey;
    cv::cvtColor(image, grey, image.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    image = grey;
  } else if (image.channels() != 1) {
    throw InputError(path + ": unsupported number of channels");
  }
  if (image.depth() == CV_8U) return image;
  if (image.depth() == CV_16U) {
    cv::Mat f;
    image.convertTo(f, CV_32F, 1.0 / 257.0);
    return f;
  }
  if (image.depth() == CV_32F) return image;
  throw InputError(path + ": unsupported pixel type for a fringe image (expected 8- or 16-bit)");
}

FringeSequenceSource::FringeSequenceSource(const std::string& dir, const DecodeOptions& options)
    : dir_(dir) {
  if (!fs::is_directory(dir)) throw InputError(dir + ": not a directory");
  const ProjectorCalibration cal =
      ReadProjectorCalibration((fs::path(dir) / "camera.json").string());
  decoder_.emplace(cal, options);
  entries_ = ListFringeFrames(dir, 3 * cal.periods.size());
  const fs::path gt = fs::path(dir) / "groundtruth.txt";
  if (fs::exists(gt)) {
    for (const auto& p : ReadTumTrajectory(gt.string()))
      truth_.emplace_back(p.timestamp, p.T_world_body);
  }
}

std::optional<Frame> FringeSequenceSource::Next() {
  last_truth_.reset();
  if (next_ >= entries_.size()) return std::nullopt;
  const FringeFrameEntry& e = entries_[next_++];
  std::vector<cv::Mat> images;
  for (const auto& p : e.paths) images.push_back(ReadFringeImage(p));
  DecodedFringes decoded;
  try {
    decoded = decoder_->Decode(images);
  } catch (const InputError& err) {
    throw InputError(e.paths.front() + " (frame " + e.stamp + "): " + err.what());
  }
  Frame frame;
  frame.timestamp = e.timestamp;
  decoded.texture.convertTo(frame.image, CV_8U);  // saturating round
  frame.depth = decoded.depth;
  frame.valid = decoded.valid;
  frame.camera = decoder_->calibration().camera;
  frame.fringe = std::move(images);
  frame.source = e.paths.front();
  FrameTruth truth;
  if (!truth_.empty()) {
    auto it = std::lower_bound(truth_.begin(), truth_.end(), e.timestamp,
                               [](const auto& a, double t) { return a.first < t; });
    double best = 1e300;
    const Pose3* pose = nullptr;
    for (auto c : {it, it == truth_.begin() ? it : it - 1}) {
      if (c == truth_.end()) continue;
      if (std::abs(c->first - e.timestamp) < best) {
        best = std::abs(c->first - e.timestamp);
        pose = &c->second;
      }
    }
    if (pose && best <= 1e-3) truth.T_world_camera = *pose;
  }
  const fs::path gt = fs::path(dir_) / "depth_gt" / (e.stamp + ".tiff");
  if (fs::exists(gt)) {
    cv::Mat d = cv::imread(gt.string(), cv::IMREAD_UNCHANGED);
    if (d.empty()) throw InputError(gt.string() + ": cannot read the ground-truth depth");
    if (d.type() != CV_32FC1) throw InputError(gt.string() + ": expected CV_32FC1 depth in metres");
    if (d.size() != frame.depth.size())
      throw InputError(gt.string() + ": size does not match the fringe images");
    truth.depth = d;
  }
  if (truth.T_world_camera || !truth.depth.empty()) last_truth_ = std::move(truth);
  return frame;
}

}  // namespace cairn
