// Registration accuracy on real frames, by baseline: each frame of a TUM sequence registered to an
// earlier one (every --stride-th frame a reference, each followed up to --span frames while it
// registers them), the error of each registration against the ground truth's relative pose, in bins
// of the true rotation between the two views. It measures the constraints the keyframe graph is
// built from apart from the keyframe choice, which changes the trajectory from run to run.
//
//   cairn_registration_bench [TUM_DIR ...] [--stride N] [--span N] [--mode sift|orb]
//                            [--variants LIST] [--depth-time-compensation] [--per-registration
//                            FILE]
//
// --per-registration FILE: one JSON line per registration (reference, frame, true motion, error,
// matches, inliers, flags), for finding what the bad ones have in common.
// LIST: comma-separated of full (RANSAC, ICP, reprojection: the default), no-icp, no-reprojection,
// ransac. One JSON object per sequence, variant and bin on stdout: registrations, failed, and the
// translation (mm) and rotation (deg) errors' median, 90th percentile and RMS.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/frontend/visual_odometry.h"

namespace {

struct Errors {
  int registrations = 0, failed = 0;
  std::vector<double> translation_mm, rotation_deg;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * v.size())))];
}

double Rms(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

const char* Bin(double rotation_deg) {
  if (rotation_deg < 5) return "0-5 deg";
  if (rotation_deg < 10) return "5-10 deg";
  if (rotation_deg < 20) return "10-20 deg";
  return ">20 deg";
}

cairn::OdometryOptions VariantOptions(const std::string& variant, cairn::OdometryMode mode,
                                      bool compensate) {
  cairn::OdometryOptions o = cairn::OdometryOptions::ForMode(mode);
  o.keyframe_min_matches = 0;           // the reference stays the keyframe while it registers
  o.covisibility.window_keyframes = 1;  // no covisibility registrations
  o.compensate_depth_time = compensate;
  if (variant == "no-icp" || variant == "ransac") o.refine_with_icp = false;
  if (variant == "no-reprojection" || variant == "ransac") o.refine_with_reprojection = false;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> folders;
  int stride = 10, span = 15;
  std::string mode_name = "sift", variants_text = "full,no-icp,no-reprojection,ransac";
  bool compensate = false;
  std::string per_registration_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--stride" && i + 1 < argc)
      stride = std::max(1, std::atoi(argv[++i]));
    else if (a == "--span" && i + 1 < argc)
      span = std::max(1, std::atoi(argv[++i]));
    else if (a == "--mode" && i + 1 < argc)
      mode_name = argv[++i];
    else if (a == "--variants" && i + 1 < argc)
      variants_text = argv[++i];
    else if (a == "--per-registration" && i + 1 < argc)
      per_registration_path = argv[++i];
    else if (a == "--depth-time-compensation")
      compensate = true;
    else if (!a.empty() && a[0] != '-')
      folders.push_back(a);
    else {
      std::cerr << "registration_bench: unknown argument " << a << "\n";
      return 2;
    }
  }
  if (folders.empty()) {
    const std::string shared = CAIRN_SHARED_DATASETS_DIR;
    folders = {shared + "/rgbd/tum_fr1_xyz_first37", shared + "/rgbd/tum_fr1_rpy_first200"};
  }
  const cairn::OdometryMode mode =
      mode_name == "orb" ? cairn::OdometryMode::kOrb : cairn::OdometryMode::kSift;
  std::vector<std::string> variants;
  std::stringstream list(variants_text);
  for (std::string v; std::getline(list, v, ',');) variants.push_back(v);

  std::ofstream per_registration;
  if (!per_registration_path.empty()) {
    per_registration.open(per_registration_path);
    if (!per_registration) {
      std::cerr << "registration_bench: cannot write " << per_registration_path << "\n";
      return 2;
    }
  }
  for (const std::string& folder : folders) {
    if (!std::filesystem::exists(folder)) {
      std::cerr << "registration_bench: " << folder
                << " not found (the shared datasets are absent); skipped\n";
      continue;
    }
    try {
      cairn::TumRgbdSource source(folder);
      std::vector<cairn::Frame> frames;
      std::vector<cairn::Pose3> truth;
      for (std::size_t i = 0; i < source.Size(); ++i) {
        cairn::FrameTruth t;
        frames.push_back(source.Load(i, &t));
        truth.push_back(t.T_world_camera.value_or(cairn::Pose3()));
      }
      for (const std::string& variant : variants) {
        std::map<std::string, Errors> bins;
        for (std::size_t r = 0; r + 1 < frames.size(); r += static_cast<std::size_t>(stride)) {
          cairn::VisualOdometry odometry(VariantOptions(variant, mode, compensate));
          odometry.Process(frames[r]);
          for (std::size_t k = r + 1; k < frames.size() && k <= r + static_cast<std::size_t>(span);
               ++k) {
            const cairn::OdometryFrameResult out = odometry.Process(frames[k]);
            const cairn::Pose3 T_true = truth[r].inverse() * truth[k];
            Errors& e = bins[Bin(T_true.angle() * 180.0 / M_PI)];
            ++e.registrations;
            if (out.registration != cairn::Registration::kKeyframe || out.keyframe_id != 0) {
              ++e.failed;
              break;  // the reference changed
            }
            const cairn::Pose3 error = T_true.inverse() * out.T_world_camera;
            e.translation_mm.push_back(1e3 * error.translation.norm());
            e.rotation_deg.push_back(error.angle() * 180.0 / M_PI);
            if (per_registration.is_open())
              per_registration
                  << nlohmann::json{{"sequence", std::filesystem::path(folder).filename().string()},
                                    {"variant", variant},
                                    {"reference", r},
                                    {"frame", k},
                                    {"true_rotation_deg", T_true.angle() * 180.0 / M_PI},
                                    {"true_translation_mm", 1e3 * T_true.translation.norm()},
                                    {"translation_error_mm", e.translation_mm.back()},
                                    {"rotation_error_deg", e.rotation_deg.back()},
                                    {"keypoint_matches", out.keypoint_matches},
                                    {"inliers", out.inliers},
                                    {"refined_by_icp", out.refined_by_icp},
                                    {"refined_by_reprojection", out.refined_by_reprojection},
                                    {"icp_degenerate", out.icp_degenerate},
                                    {"degenerate", out.degenerate}}
                         .dump()
                  << "\n";
          }
          std::cerr << "\r" << std::filesystem::path(folder).filename().string() << " " << variant
                    << " reference " << r << "/" << frames.size() << std::flush;
        }
        std::cerr << "\n";
        for (const auto& [bin, e] : bins)
          std::cout << nlohmann::json{{"sequence",
                                       std::filesystem::path(folder).filename().string()},
                                      {"mode", mode_name},
                                      {"variant", variant},
                                      {"depth_time_compensation", compensate},
                                      {"true_rotation", bin},
                                      {"registrations", e.registrations},
                                      {"failed", e.failed},
                                      {"translation_mm_median", Quantile(e.translation_mm, 0.5)},
                                      {"translation_mm_p90", Quantile(e.translation_mm, 0.9)},
                                      {"translation_mm_rms", Rms(e.translation_mm)},
                                      {"rotation_deg_median", Quantile(e.rotation_deg, 0.5)},
                                      {"rotation_deg_p90", Quantile(e.rotation_deg, 0.9)},
                                      {"rotation_deg_rms", Rms(e.rotation_deg)}}
                           .dump()
                    << std::endl;
      }
    } catch (const std::exception& e) {
      std::cerr << "registration_bench: " << folder << ": " << e.what() << "\n";
      return 1;
    }
  }
  return 0;
}
