// cairn synth --out DIR [--scene FILE | --seed N] [--trajectory loop|traverse|FILE] [--frames N]
//   [--place [--place-height M] [--place-scale S] [--place-tilt DEG] [--place-yaw DEG]]
//             [--sensor none|kinect|tof|structured-light] [--width W --height H]:
// renders a synthetic rubble sequence into a TUM-layout folder
// (cairn/datasets/synthetic/sequence.h).

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sequence.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/datasets/synthetic/trajectory_placement.h"
#include "cairn/graph/error.h"
#include "cli/commands.h"
#include "cli/synth.h"
#include "cli/terminal.h"

namespace cairn::cli {
namespace {

const CLI::Validator kNotNegative(
    [](std::string& text) -> std::string {
      return text.find('-') != std::string::npos ? "Value " + text + " is negative" : "";
    },
    "");

}  // namespace

void RunSynth(const SynthArgs& args, bool seed_given) {
  using namespace cairn::synthetic;
#if defined(__GLIBC__)
  // Every frame allocates and frees a dozen multi-megabyte images. With glibc's defaults those
  // come fresh from the kernel each time (mmap / heap trimming), and the page faults cost more than
  // the rendering itself (measured: 20 ms of 25 ms per depth-only frame). Keep them in the heap.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
  const std::optional<SensorModel> sensor = SensorModelFromString(args.sensor);
  if (!sensor)
    throw InputError("--sensor: '" + args.sensor +
                     "' is not a sensor model (use none, kinect, tof or structured-light)");
  const SensorModel model = *sensor;
  if (!(args.fps > 0) || !std::isfinite(args.fps)) throw InputError("--fps must be positive");
  if (!(args.speed_mm_s >= 0) || !std::isfinite(args.speed_mm_s))
    throw InputError("--speed must be >= 0");
  Scene scene;
  if (!args.scene.empty()) {
    if (seed_given)
      throw InputError("--scene and --seed exclude each other (the scene file has its seed)");
    scene = ReadSceneJson(args.scene);
  } else {
    SceneOptions o;
    o.seed = args.seed;
    scene = GenerateRubbleScene(o);
  }
  TrajectoryOptions topt;
  topt.frames = args.frames;
  topt.fps = args.fps;
  topt.speed = args.speed_mm_s / 1000.0;
  if (!(args.loop_overlap >= 0.0 && args.loop_overlap <= 1.0))
    throw InputError("--loop-overlap must be in [0, 1]");
  topt.loop_overlap = args.loop_overlap;
  topt.anchor = !args.raw_trajectory && !args.place;
  Trajectory trajectory = MakeTrajectory(args.trajectory, scene.room_size, topt);
  if (trajectory.empty()) throw InputError("--trajectory: no poses");
  std::string placement_text;
  if (args.place) {
    if (args.trajectory == "loop" || args.trajectory == "traverse")
      throw InputError("--place: only for a TUM trajectory file (--trajectory FILE)");
    PlacementOptions placement_options;
    if (args.place_height >= 0) placement_options.height = args.place_height;
    placement_options.scale = args.place_scale;
    placement_options.tilt_deg = args.place_tilt_deg;
    placement_options.yaw_deg = args.place_yaw_deg;
    Placement placement;
    trajectory = PlaceTrajectory(trajectory, scene, placement_options, &placement);
    placement_text = placement.Describe();
  }

  SequenceOptions options;
  options.camera = SyntheticCamera(args.width, args.height, model);
  options.sensor.model = model;
  options.noise_seed = MixSeed(scene.seed, 0x5E9);
  if (args.relight_from > 0) {
    if (args.relight_direction.size() != 3)
      throw InputError("--relight-direction: three numbers (x, y, z)");
    Relighting relight;
    relight.from_frame = args.relight_from;
    relight.light_direction_world = Eigen::Vector3d(
        args.relight_direction[0], args.relight_direction[1], args.relight_direction[2]);
    relight.ambient = args.relight_ambient;
    options.relight = relight;
    SceneForFrame(scene, options, relight.from_frame);  // checks the values before rendering
  }
  const bool draw = !args.quiet && StderrIsTerminal();
  const auto start = std::chrono::steady_clock::now();
  if (draw) {
    options.progress = [&](std::size_t done, std::size_t total) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::ostringstream line;
      line << ProgressBar("synth", done, total) << "  " << static_cast<int>(elapsed) << " s";
      ProgressLine(line.str());
    };
  }
  const SequenceStats stats = WriteSequence(args.out, scene, trajectory, options);
  if (draw) EndProgress();
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!args.quiet) {
    std::cout << "synth: " << stats.frames << " frames (" << args.width << "x" << args.height
              << ", sensor " << ToString(model) << ", trajectory " << args.trajectory << ") -> "
              << args.out << " in " << static_cast<int>(total * 10 + 0.5) / 10.0 << " s (render "
              << static_cast<int>(1000 * stats.render_seconds / stats.frames) << " ms/frame, write "
              << static_cast<int>(1000 * stats.write_seconds / stats.frames) << " ms/frame)\n";
    if (!placement_text.empty()) std::cout << "synth: " << placement_text << "\n";
  }
}

void AddSynthCommand(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth", "Render a synthetic rubble-scene sequence (TUM layout with ground truth)");
  cmd->add_option("--out", args->out, "Output folder (created)")->required();
  auto* scene =
      cmd->add_option("--scene", args->scene, "Scene JSON file (datasets/synthetic/*.json)");
  auto* seed = cmd->add_option("--seed", args->seed, "Seed of a generated scene (default 1)")
                   ->check(kNotNegative);
  scene->excludes(seed);
  cmd->add_option(
         "--trajectory", args->trajectory,
         "traverse (slow robot, 15 mm/s), loop (once round the room), or a TUM trajectory file")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "Number of frames (TUM file: at most; 0 = all)")
      ->check(kNotNegative)
      ->capture_default_str();
  cmd->add_option("--sensor", args->sensor,
                  "Depth sensor model: none, kinect, tof, structured-light")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "kinect", "tof", "structured-light"}));
  cmd->add_option("--width", args->width, "Image width")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  cmd->add_option("--height", args->height, "Image height")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  cmd->add_option("--speed", args->speed_mm_s, "Traverse speed, mm/s")->capture_default_str();
  cmd->add_option(
      "--relight-from", args->relight_from,
      "From this frame on, another light (a revisit at another time of day; 0 = never)");
  cmd->add_option("--relight-direction", args->relight_direction,
                  "The other light's direction of travel (x y z, world frame)")
      ->expected(3)
      ->capture_default_str();
  cmd->add_option("--relight-ambient", args->relight_ambient, "The other light's ambient share")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--loop-overlap", args->loop_overlap,
                  "Loop trajectory: share of the lap driven again at the end (its revisit)")
      ->capture_default_str();
  cmd->add_option("--fps", args->fps,
                  "Frame rate (built-in trajectories; TUM files are thinned to it)")
      ->capture_default_str();
  cmd->add_flag(
      "--raw-trajectory", args->raw_trajectory,
      "TUM file: keep its world frame (default: move its first pose to the traverse start)");
  auto* place = cmd->add_flag(
      "--place", args->place,
      "TUM file: put the recorded motion inside the scene: centred in the room, scaled down only "
      "to fit 1 m inside the walls, at its recorded height (world z up), raised until every "
      "camera is 0.25 m clear of the scene; the summary says how");
  place->excludes(cmd->get_option("--raw-trajectory"));
  cmd->add_option("--place-height", args->place_height,
                  "With --place: mean camera height, m (default: the recording's)")
      ->check(CLI::Range(0.0, 2.4))
      ->needs(place);
  cmd->add_option("--place-scale", args->place_scale,
                  "With --place: scale of the positions (default: 1, or less to fit)")
      ->check(CLI::Range(0.01, 10.0))
      ->needs(place);
  cmd->add_option("--place-tilt", args->place_tilt_deg,
                  "With --place: extra downward pitch of every camera, degrees")
      ->check(CLI::Range(-90.0, 90.0))
      ->needs(place);
  cmd->add_option("--place-yaw", args->place_yaw_deg,
                  "With --place: turn the motion about the vertical, degrees")
      ->check(CLI::Range(-360.0, 360.0))
      ->needs(place);
  cmd->add_flag("--quiet,-q", args->quiet, "No progress and no summary");
  cmd->callback([args, seed]() {
    if (args->frames == 0 && (args->trajectory == "loop" || args->trajectory == "traverse"))
      throw InputError("--frames must be at least 1 for the built-in trajectories");
    RunSynth(*args, seed->count() > 0);
  });
}

}  // namespace cairn::cli
