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
  const auto start = std::chrono::steady_clock::now();
  try {
    for (std::size_t i = 0; total == 0 || i < total; ++i) {
      std::optional<Frame> frame = source.Next();
      if (!frame) break;
      const FrameTruth* truth = source.LastTruth();
      recall.Expect(truth != nullptr ? *truth : FrameTruth{});
      const OdometryFrameResult r = odometry.Process(*frame);
      run.trajectory.push_back({r.timestamp, r.T_world_camera});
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
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
                run.stats.times().evaluation / 1000.0;
  if (run.trajectory.empty()) throw InputError("odometry: the source has no frames");
  return run;
}

}  // namespace cairn::evaluation
