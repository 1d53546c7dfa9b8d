// The frontend node on frames from rt/cairn/rgbd (FrontendNode::RunOnTopic): frames of its robot
// are processed exactly as from a FrameSource, other robots' frames are ignored, malformed samples
// are counted and skipped.
#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/dds/conversions.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/topics.h"
#include "cairn/dds/wait.h"
#include "cairn/dds/writer.h"
#include "cairn/nodes/frontend_node.h"
#include "nodes/backend_process.h"

namespace cairn::nodes {
namespace {

using namespace std::chrono_literals;

// `frame` as an rt/cairn/rgbd record: colour bgr8, depth 32FC1 in metres (exact floats).
dds::RgbdFrameRecord RecordOf(const Frame& frame, RobotId robot, SequenceNumber sequence) {
  dds::RgbdFrameRecord r;
  r.header.stamp = dds::Stamp::FromSeconds(frame.timestamp);
  r.header.frame_id = "camera_optical";
  r.robot = robot;
  r.sequence = sequence;
  r.width = static_cast<std::uint32_t>(frame.image.cols);
  r.height = static_cast<std::uint32_t>(frame.image.rows);
  r.colour_encoding = "bgr8";
  r.depth_encoding = "32FC1";
  r.depth_scale = 1.0;
  const cv::Mat colour = frame.image.isContinuous() ? frame.image : frame.image.clone();
  const cv::Mat depth = frame.depth.isContinuous() ? frame.depth : frame.depth.clone();
  r.colour.assign(colour.data, colour.data + colour.total() * colour.elemSize());
  r.depth.assign(depth.data, depth.data + depth.total() * depth.elemSize());
  r.fx = frame.camera.fx;
  r.fy = frame.camera.fy;
  r.cx = frame.camera.cx;
  r.cy = frame.camera.cy;
  return r;
}

TEST(FrontendTopic, FramesFromTheRgbdTopicAreProcessedLikeFramesFromASource) {
  synthetic::TrajectoryOptions to;
  to.frames = 6;
  to.speed = 0.10;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  const synthetic::Scene scene = synthetic::GenerateRubbleScene(synthetic::SceneOptions{});
  std::vector<Frame> frames;
  for (const StampedPose& p : truth) {
    synthetic::SensorConfig sensor;
    sensor.model = synthetic::SensorModel::kKinect;
    frames.push_back(
        synthetic::SimulateFrame(scene, PinholeCamera{}, p.T_world_body, p.timestamp, sensor, 11)
            .frame);
  }
  // The reference sees what a topic frame carries: image, depth, camera and the stamp as sent
  // (no validity mask).
  VisualOdometry reference;
  std::vector<Pose3> expected;
  for (const Frame& f : frames) {
    Frame sent;
    sent.timestamp = dds::Stamp::FromSeconds(f.timestamp).ToSeconds();
    sent.image = f.image;
    sent.depth = f.depth;
    sent.camera = f.camera;
    expected.push_back(reference.Process(sent).T_world_camera);
  }

  FrontendNodeOptions options;
  options.node.domain = test::TestDomain();
  options.node.topic_suffix = test::TopicSuffix();
  options.node.robot = 3;
  options.wait_for_backend = 0ms;
  options.progress = false;
  options.keep_keyframe_clouds = false;
  FrontendNode node(options);
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> processed{0};
  std::thread runner([&] {
    node.RunOnTopic(stop, [&](std::size_t, const OdometryFrameResult&) { ++processed; });
  });

  const dds::Participant camera(options.node.domain, "");
  const dds::Topic<dds::msg::RgbdFrame> topic(camera, options.node.Topic(dds::topics::kRgbd));
  const dds::Writer<dds::msg::RgbdFrame> writer(camera, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, 60s));
  // Keep-last 2 on the wire: one frame at a time, each after the previous one was processed.
  SequenceNumber sequence = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const dds::RgbdFrameRecord record = RecordOf(frames[i], 3, ++sequence);
    if (i == 2) {
      // Another robot's frame and a malformed one (colour too short) come first: both skipped.
      writer.Write(dds::ToIdl(RecordOf(frames[i], 4, 1)).msg);
      dds::Outgoing<dds::msg::RgbdFrame> bad = dds::ToIdl(record);
      bad.msg.colour._length -= 3;
      writer.Write(bad.msg);
    }
    writer.Write(dds::ToIdl(record).msg);
    ASSERT_TRUE(dds::PollUntil([&] { return processed.load() == i + 1; }, 60s)) << "frame " << i;
  }
  ASSERT_TRUE(dds::PollUntil([&] { return node.RejectedFrameSamples() == 1; }, 60s));
  stop = true;
  runner.join();

  EXPECT_EQ(processed.load(), frames.size());
  EXPECT_EQ(node.RejectedFrameSamples(), 1u);
  ASSERT_EQ(node.Frames().size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_LT((node.Frames()[i].T_world_camera.translation - expected[i].translation).norm(), 1e-9)
        << "frame " << i;
    EXPECT_LT(node.Frames()[i].T_world_camera.rotation.angularDistance(expected[i].rotation), 1e-9)
        << "frame " << i;
  }
  EXPECT_GE(node.LastKeyframeSequence(), 1);
}

}  // namespace
}  // namespace cairn::nodes
