#pragma once
// `cairn synth`'s work, for the commands that make a sequence first (`cairn demo`).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cairn::cli {

struct SynthArgs {
  std::string out;
  std::string scene;  // scene JSON file; "" = the generated scene of `seed`
  std::uint64_t seed = 1;
  std::string trajectory = "traverse";
  std::size_t frames = 300;
  std::string sensor = "kinect";
  int width = 640;
  int height = 480;
  double speed_mm_s = 15.0;
  double fps = 30.0;
  double loop_overlap = 0.1;  // loop: share of the lap driven again at the end, in [0, 1]
  // From this frame on (0 = never) the scene is lit by relight_direction and relight_ambient.
  std::size_t relight_from = 0;
  std::vector<double> relight_direction = {-0.6, 0.4, -0.5};
  double relight_ambient = 0.2;
  bool raw_trajectory = false;
  // TUM file placed inside the scene (datasets' PlaceTrajectory) instead of re-anchored.
  bool place = false;
  double place_height = -1;  // < 0: the recording's mean height
  double place_scale = 0;    // 0: 1, or less to fit the room
  double place_tilt_deg = 0;
  double place_yaw_deg = 0;
  bool quiet = false;
};

// Renders the sequence into args.out (cairn/datasets/synthetic/sequence.h), with a progress line on
// a terminal and a summary line on standard output unless quiet. `seed_given`: --seed was given (it
// excludes --scene). Throws InputError for bad arguments or unwritable files.
void RunSynth(const SynthArgs& args, bool seed_given);

}  // namespace cairn::cli
