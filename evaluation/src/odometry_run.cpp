#include "cairn/evaluation/odometry_run.h"

#include <chrono>
#include <optional>

#include "cairn/evaluation/recall_observer.h"
#include "cairn/graph/error.h"

namespace cairn::evaluation {

OdometryRun RunOdometry(FrameSource& source, VisualOdometry& odometry,
                        const OdometryRunOptions& options) {
  RecallObserver recall(odometry.options());
  odometry.AddObserver(&recall);
  const std::size_t known = source.Size();
  const std::size_t total = options.max_frames > 0 && (known == 0 || options.max_frames < known)
                                ? options.max_frames
                                : known;
  OdometryRun run;
  std::optional<LocalMapper> mapper;
  if (options.local_map) mapper.emplace(odometry, *options.local_map);
  const auto start = std::chrono::steady_clock::now();
  try {
    for (std::size_t i = 0; total == 0 || i < total; ++i) {
      std::optional<Frame> frame = source.Next();
      if (!frame) break;
      const FrameTruth* truth = source.LastTruth();
      recall.Expect(truth != nullptr ? *truth : FrameTruth{});
      const OdometryFrameResult r = mapper ? mapper->Process(*frame) : odometry.Process(*frame);
      run.online_trajectory.push_back({r.timestamp, r.T_world_camera});
      run.stats.Add(i, r);
      run.stats.AddRecall(recall.Last());
      if (options.on_frame) options.on_frame(i, r);
      if (options.progress) options.progress(i + 1, total, r, odometry.Keyframes().size());
    }
  } catch (...) {
    odometry.RemoveObserver(&recall);
    throw;
  }
  odometry.RemoveObserver(&recall);
  if (mapper) {
    mapper->Finish();
    run.trajectory = mapper->FinalTrajectory();
    run.local_map = mapper->report();
  } else {
    run.trajectory = run.online_trajectory;
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
                run.stats.times().evaluation / 1000.0;
  if (run.trajectory.empty()) throw InputError("odometry: the source has no frames");
  return run;
}

}  // namespace cairn::evaluation
