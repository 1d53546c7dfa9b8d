// Frame rates of the synthetic generator (render + sensor model), of the fringe decoder and of the
// image encoding of a written frame at 640x480, single thread (Google Benchmark). Results go to
// docs/benchmarks.md.

#include <benchmark/benchmark.h>

#include "cairn/datasets/synthetic/image_files.h"
#include "cairn/datasets/synthetic/renderer.h"
#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/sequence.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/frontend/structured_light.h"

namespace {

using namespace cairn;
using namespace cairn::synthetic;

struct Fixture {
  Scene scene = GenerateRubbleScene(SceneOptions{});
  Trajectory trajectory = TraverseTrajectory(scene.room_size, TrajectoryOptions{});
};

const Fixture& Data() {
  static const Fixture fixture;
  return fixture;
}

void BM_RenderView(benchmark::State& state) {
  const auto& d = Data();
  const PinholeCamera camera = SyntheticCamera(640, 480, SensorModel::kNone);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& pose = d.trajectory[(k++ * 37) % d.trajectory.size()].T_world_body;
    benchmark::DoNotOptimize(RenderView(d.scene, camera, pose));
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel("640x480, default rubble scene, traverse poses");
}

void BM_SimulateFrame(benchmark::State& state) {
  const auto& d = Data();
  SensorConfig sensor;
  sensor.model = static_cast<SensorModel>(state.range(0));
  const PinholeCamera camera = sensor.model == SensorModel::kStructuredLight
                                   ? sensor.rig.camera
                                   : SyntheticCamera(640, 480, sensor.model);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = (k++ * 37) % d.trajectory.size();
    benchmark::DoNotOptimize(SimulateFrame(d.scene, camera, d.trajectory[i].T_world_body,
                                           d.trajectory[i].timestamp, sensor, i));
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  static const char* names[] = {"none", "kinect", "tof", "structured-light"};
  state.SetLabel(std::string("640x480, sensor ") + names[state.range(0) & 3]);
}

void BM_DecodeFringes(benchmark::State& state) {
  const auto& d = Data();
  SensorConfig sensor;
  sensor.model = SensorModel::kStructuredLight;
  const Frame frame =
      SimulateFrame(d.scene, sensor.rig.camera, d.trajectory[0].T_world_body, 0.0, sensor, 1).frame;
  const FringeDecoder decoder(sensor.rig);
  for (auto _ : state) benchmark::DoNotOptimize(decoder.Decode(frame.fringe));
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel("640x480, " + std::to_string(frame.fringe.size()) + " fringe images per frame");
}

// Encoding the files WriteSequence writes for one structured-light frame (15 fringe PNGs, colour,
// 16-bit depth, visibility mask; depth, object and face id TIFFs), without the disk.
void BM_EncodeFrameFiles(benchmark::State& state) {
  const auto& d = Data();
  SensorConfig sensor;
  sensor.model = SensorModel::kStructuredLight;
  cv::Mat visible;
  const SimulatedFrame simulated = SimulateFrame(
      d.scene, sensor.rig.camera, d.trajectory[0].T_world_body, 0.0, sensor, 1, &visible);
  const Frame& frame = simulated.frame;
  cv::Mat depth16;
  frame.depth.convertTo(depth16, CV_16U, 5000.0);
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const cv::Mat& fringe : frame.fringe) bytes += EncodePng(fringe, PngFilter::kUp).size();
    bytes += EncodePng(frame.image, PngFilter::kAverage).size();
    bytes += EncodePng(depth16, PngFilter::kSub).size();
    bytes += EncodePng(visible, PngFilter::kUp).size();
    bytes += EncodeTiff(simulated.truth.depth).size();
    bytes += EncodeTiff(simulated.truth.object_ids).size();
    bytes += EncodeTiff(simulated.truth.face_ids).size();
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  state.SetLabel("640x480 structured-light frame, " + std::to_string(frame.fringe.size() + 6) +
                 " images");
}

BENCHMARK(BM_RenderView)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EncodeFrameFiles)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateFrame)
    ->Arg(static_cast<int>(SensorModel::kNone))
    ->Arg(static_cast<int>(SensorModel::kKinect))
    ->Arg(static_cast<int>(SensorModel::kTof))
    ->Arg(static_cast<int>(SensorModel::kStructuredLight))
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeFringes)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
