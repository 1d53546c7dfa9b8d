#pragma once
// The synthetic sequences the frontend benchmarks run on (cairn_odometry_bench --synthetic,
// cairn_cluster_recall_bench): the default rubble scene along a named trajectory ("traverse",
// "loop"), rendered at 640x480 through a sensor model, the sensor noise seeded by the scene's seed
// (`cairn synth` mixes that seed with a constant, so its folders differ from these in the noise).
#include <cstddef>
#include <string>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sequence.h"
#include "cairn/datasets/synthetic/trajectories.h"

inline cairn::synthetic::SyntheticSource RubbleBenchSequence(const cairn::synthetic::Scene& scene,
                                                             const std::string& trajectory_name,
                                                             std::size_t frames,
                                                             cairn::synthetic::SensorModel model) {
  using namespace cairn::synthetic;
  TrajectoryOptions to;
  to.frames = frames;
  SequenceOptions sequence;
  sequence.camera = SyntheticCamera(640, 480, model);
  sequence.sensor.model = model;
  sequence.noise_seed = scene.seed;
  return SyntheticSource(scene, MakeTrajectory(trajectory_name, scene.room_size, to), sequence);
}
