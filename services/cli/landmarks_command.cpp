// cairn landmarks --tum DIR --frame K [--out FILE.png] [--mode sift|orb] [--max-matches N]: runs
// the frontend up to frame K and draws that frame's keypoints, landmark clusters and its cluster
// matches to the keyframe it was registered to, side by side (evaluation/landmark_picture.h).

#include <iostream>
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cairn/evaluation/landmark_picture.h"
#include "cairn/frontend/frame_detail_observer.h"
#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/error.h"
#include "cli/commands.h"

namespace cairn::cli {
namespace {

struct LandmarksArgs {
  std::string tum;
  std::size_t frame = 1;
  std::string out = "landmarks.png";
  std::string mode = "sift";
  std::string intrinsics;
  std::size_t max_matches = 80;
};

void RunLandmarks(const LandmarksArgs& args) {
  TumRgbdOptions source_options;
  source_options.intrinsics = args.intrinsics;
  TumRgbdSource source(args.tum, source_options);
  if (args.frame >= source.Size())
    throw InputError("--frame " + std::to_string(args.frame) + ": " + args.tum + " has " +
                     std::to_string(source.Size()) + " frames");
  OdometryOptions options =
      OdometryOptions::ForMode(*OdometryModeFromString(args.mode));  // --mode: IsMember
  // The frame's registration to its keyframe is all the picture shows: the covisibility window's
  // registrations and the optimiser change neither the keyframes nor that registration.
  options.covisibility.window_keyframes = 1;
  VisualOdometry odometry(options);
  FrameDetailObserver detail_observer(options.ransac.inlier_threshold_m);
  std::map<int, std::size_t> keyframe_frame;  // keyframe id -> frame index
  std::map<int, OdometryKeyframe> keyframe_data;
  OdometryFrameResult last;
  for (std::size_t i = 0; i <= args.frame; ++i) {
    if (i == args.frame) odometry.AddObserver(&detail_observer);  // the drawn frame only
    last = odometry.Process(source.Load(i));
    if (last.is_keyframe) keyframe_frame[last.keyframe_id] = i;
  }
  const OdometryFrameDetail& detail = detail_observer.Last();
  const Frame current = source.Load(args.frame);
  Frame reference_frame;
  evaluation::ReferenceView reference;
  if (detail.reference_keyframe >= 0 && keyframe_frame.count(detail.reference_keyframe) != 0) {
    reference.frame_index = keyframe_frame.at(detail.reference_keyframe);
    reference_frame = source.Load(reference.frame_index);
    reference.frame = &reference_frame;
    reference.keyframe =
        &odometry.Keyframes().at(static_cast<std::size_t>(detail.reference_keyframe));
  }
  const evaluation::LandmarkPicture picture =
      evaluation::DrawLandmarkPicture(current, args.frame, detail, reference, [&] {
        evaluation::LandmarkPictureOptions o;
        o.max_matches = args.max_matches;
        return o;
      }());
  if (!cv::imwrite(args.out, picture.image)) throw InputError("cannot write " + args.out);
  std::cout << "landmarks: " << picture.caption << " -> " << args.out << "\n";
}

}  // namespace

void AddLandmarksCommand(CLI::App& app) {
  auto args = std::make_shared<LandmarksArgs>();
  CLI::App* cmd = app.add_subcommand(
      "landmarks", "Draw a frame's keypoints, landmark clusters and matches to its keyframe (PNG)");
  cmd->add_option("--tum", args->tum, "TUM-layout folder")->required();
  cmd->add_option("--frame", args->frame, "Frame index (0-based)")->required();
  cmd->add_option("--out", args->out, "Output image (PNG)")->capture_default_str();
  cmd->add_option("--mode", args->mode, "sift, orb or dsig")
      ->capture_default_str()
      ->check(CLI::IsMember({"sift", "orb", "dsig"}));
  cmd->add_option("--intrinsics", args->intrinsics, "fr1, fr2, fr3, ros-default or a camera.json");
  cmd->add_option("--max-matches", args->max_matches,
                  "Match lines drawn at most (an even sample, the disagreeing ones first)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd->callback([args]() { RunLandmarks(*args); });
}

}  // namespace cairn::cli
