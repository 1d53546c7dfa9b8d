// The landmark picture on a synthetic pair: size with its caption bar and legend, the match
// sample bounded, the panels labelled.
#include "cairn/evaluation/landmark_picture.h"

#include <gtest/gtest.h>

#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/frontend/frame_detail_observer.h"
#include "cairn/frontend/visual_odometry.h"

namespace cairn::evaluation {
namespace {

TEST(LandmarkPicture, DrawsASampleOfTheMatchesWithCaptionAndLegend) {
  const synthetic::Scene scene = synthetic::GenerateRubbleScene(synthetic::SceneOptions{});
  synthetic::TrajectoryOptions to;
  to.frames = 2;
  to.speed = 0.3;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  synthetic::SensorConfig sensor;
  std::vector<Frame> frames;
  for (const StampedPose& p : truth)
    frames.push_back(
        synthetic::SimulateFrame(scene, PinholeCamera{}, p.T_world_body, p.timestamp, sensor, 1)
            .frame);
  OdometryOptions options;
  options.covisibility.window_keyframes = 1;
  VisualOdometry odometry(options);
  FrameDetailObserver observer(options.ransac.inlier_threshold_m);
  odometry.Process(frames[0]);
  odometry.AddObserver(&observer);
  odometry.Process(frames[1]);
  const OdometryFrameDetail& detail = observer.Last();
  ASSERT_EQ(detail.reference_keyframe, 0);
  ReferenceView reference{&frames[0], &odometry.Keyframes()[0], 0};

  LandmarkPictureOptions few;
  few.max_matches = 10;
  const LandmarkPicture sampled = DrawLandmarkPicture(frames[1], 1, detail, reference, few);
  EXPECT_EQ(sampled.image.cols, 2 * frames[1].image.cols);
  EXPECT_GT(sampled.image.rows, frames[1].image.rows);  // the caption bar and the legend
  ASSERT_GT(sampled.matches, 10u);
  EXPECT_EQ(sampled.matches_drawn, 10u);
  EXPECT_NE(sampled.caption.find("frame 1"), std::string::npos);

  const LandmarkPicture all = DrawLandmarkPicture(frames[1], 1, detail, reference, {100000, 400});
  EXPECT_EQ(all.matches_drawn, all.matches);
  // Without a reference: the first keyframe, nothing drawn between the panels.
  const LandmarkPicture first = DrawLandmarkPicture(frames[0], 0, detail, ReferenceView{});
  EXPECT_EQ(first.matches_drawn, 0u);
  EXPECT_NE(first.caption.find("first keyframe"), std::string::npos);
}

}  // namespace
}  // namespace cairn::evaluation
