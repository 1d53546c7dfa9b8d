#include "cairn/nodes/frontend_node.h"

#include <unistd.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cairn/dds/conversions.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/reader.h"
#include "cairn/dds/topic.h"
#include "cairn/dds/waitset.h"
#include "cairn/dds/writer.h"
#include "rgbd_frame.h"

namespace cairn::nodes {
namespace {

using Clock = std::chrono::steady_clock;

ClusterSummary Summarise(const LandmarkCluster& cluster) {
  ClusterSummary s;
  s.id = static_cast<std::uint32_t>(cluster.id);
  s.centroid = cluster.centroid_camera;
  s.extent = cluster.extent.cwiseMax(0.0);
  s.keypoint_count = static_cast<std::uint32_t>(cluster.keypoints.size());
  return s;
}

// A one-line progress display on standard error, drawn only when it is a terminal.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO) == 1) {}
  ~Progress() {
    if (drawn_) std::fputc('\n', stderr);
  }
  void Show(const std::string& text) {
    if (!enabled_) return;
    std::fprintf(stderr, "\r\033[2K%s", text.c_str());
    std::fflush(stderr);
    drawn_ = true;
  }

 private:
  bool enabled_;
  bool drawn_ = false;
};

}  // namespace

struct FrontendNode::Impl {
  explicit Impl(const FrontendNodeOptions& o)
      : options(o),
        odometry(o.odometry),
        participant(o.node.domain, o.node.cyclone_config),
        keyframe_topic(participant, o.node.Topic(dds::topics::kKeyframes)),
        constraint_topic(participant, o.node.Topic(dds::topics::kConstraints)),
        status_topic(participant, o.node.Topic(dds::topics::kStatus)),
        keyframe_writer(participant, keyframe_topic),
        constraint_writer(participant, constraint_topic),
        status_reader(participant, status_topic) {}

  void Publish(const OdometryKeyframe& kf) {
    if (!waited_for_backend) {
      waited_for_backend = true;
      if (options.wait_for_backend.count() > 0 &&
          !keyframe_writer.WaitForReaders(1, options.wait_for_backend)) {
        std::fprintf(stderr,
                     "%s: warning: no reader of %s after %lld ms; publishing anyway (keyframes "
                     "are volatile, constraints transient-local)\n",
                     options.name.c_str(), keyframe_topic.name().c_str(),
                     static_cast<long long>(options.wait_for_backend.count()));
      }
    }
    const RobotId robot = options.node.robot;
    KeyframeRecord record;
    record.robot = robot;
    record.keyframe = kf.id;
    record.sequence = ++keyframe_sequence;
    record.stamp = kf.timestamp;
    record.T_world_keyframe = kf.T_world_camera;
    record.clusters.reserve(kf.clusters.size());
    for (const LandmarkCluster& c : kf.clusters)
      if (!c.weak) record.clusters.push_back(Summarise(c));  // the landmarks
    keyframe_writer.Write(dds::ToIdl(record).msg);

    if (kf.constraint_from_previous)
      WriteConstraint(*kf.constraint_from_previous, kf.timestamp, kf.constraint_is_fallback);
    for (const Constraint3& c : kf.covisibility_constraints)
      WriteConstraint(c, kf.timestamp, false);
  }

  void WriteConstraint(const Constraint3& c, double stamp, bool fallback) {
    const RobotId robot = options.node.robot;
    ConstraintRecord constraint;
    constraint.from = {robot, c.from};
    constraint.to = {robot, c.to};
    constraint.kind = c.kind;
    constraint.T_from_to = c.T_from_to;
    // Symmetrised exactly: the receiver checks symmetry to a relative 1e-9.
    constraint.information = 0.5 * (c.information + c.information.transpose());
    constraint.producer = robot;
    constraint.sequence = ++constraint_sequence;
    constraint.stamp = stamp;
    constraint.fallback = fallback;
    constraint_writer.Write(dds::ToIdl(constraint).msg);
  }

  // Takes the status samples there are and raises the acknowledged marks of this robot's streams.
  void TakeStatus() {
    const dds::Loan<dds::msg::NodeStatus> loan = status_reader.Take();
    loan.ForEachValid([&](const dds::msg::NodeStatus& message) {
      try {
        const dds::NodeStatusRecord status = dds::FromIdl(message);
        for (const dds::StreamSequence& s : status.acknowledged) {
          if (s.stream.producer != options.node.robot) continue;
          SequenceNumber& mark = s.stream.kind == StreamKind::kKeyframes ? acknowledged_keyframes
                                                                         : acknowledged_constraints;
          mark = std::max(mark, s.sequence);
        }
      } catch (const dds::SampleError&) {
        ++rejected_status_samples;  // another node's malformed status: not ours to act on
      }
    });
  }

  FrontendNodeOptions options;
  VisualOdometry odometry;
  dds::Participant participant;
  dds::Topic<dds::msg::Keyframe> keyframe_topic;
  dds::Topic<dds::msg::Constraint> constraint_topic;
  dds::Topic<dds::msg::NodeStatus> status_topic;
  dds::Writer<dds::msg::Keyframe> keyframe_writer;
  dds::Writer<dds::msg::Constraint> constraint_writer;
  dds::Reader<dds::msg::NodeStatus> status_reader;

  std::vector<FrontendFrameRecord> frames;
  std::vector<KeyframeCloud> clouds;
  std::map<VertexId, Pose3> T_world_keyframe;  // the frontend's estimate per keyframe id
  SequenceNumber keyframe_sequence = 0;
  SequenceNumber constraint_sequence = 0;
  SequenceNumber acknowledged_keyframes = 0;
  SequenceNumber acknowledged_constraints = 0;
  bool waited_for_backend = false;
  TruthObserver* truth_observer = nullptr;
  std::size_t rejected_frame_samples = 0;
  std::size_t rejected_status_samples = 0;
};

FrontendNode::FrontendNode(const FrontendNodeOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}

FrontendNode::~FrontendNode() = default;

OdometryFrameResult FrontendNode::Process(const Frame& frame, const FrameTruth* truth) {
  Impl& m = *impl_;
  if (m.truth_observer != nullptr)
    m.truth_observer->Expect(truth != nullptr ? *truth : FrameTruth{});
  OdometryFrameResult r = m.odometry.Process(frame);
  if (r.is_keyframe) {
    const OdometryKeyframe& kf = m.odometry.Keyframes().back();
    m.T_world_keyframe[kf.id] = kf.T_world_camera;
    if (m.options.keep_keyframe_clouds)
      m.clouds.push_back(SampleKeyframeCloud(frame, m.options.node.robot, kf.id, m.options.map));
    m.Publish(kf);
  }
  const auto kf = m.T_world_keyframe.find(r.keyframe_id);
  if (kf == m.T_world_keyframe.end())
    throw std::logic_error("frontend: frame registered to unknown keyframe " +
                           std::to_string(r.keyframe_id));
  FrontendFrameRecord record;
  record.timestamp = r.timestamp;
  record.keyframe = kf->first;
  record.T_keyframe_camera = kf->second.inverse() * r.T_world_camera;
  record.T_world_camera = r.T_world_camera;
  if (truth) record.T_world_camera_truth = truth->T_world_camera;
  m.frames.push_back(record);
  return r;
}

std::size_t FrontendNode::Run(FrameSource& source, const std::atomic<bool>& stop,
                              const FrameObserver& observer, std::size_t max_frames) {
  const std::size_t known = source.Size();
  const std::size_t total =
      max_frames > 0 && (known == 0 || max_frames < known) ? max_frames : known;
  Progress progress(impl_->options.progress);
  const auto start = Clock::now();
  std::size_t done = 0;
  while (!stop.load() && (max_frames == 0 || done < max_frames)) {
    std::optional<Frame> frame = source.Next();
    if (!frame) break;
    const OdometryFrameResult r = Process(*frame, source.LastTruth());
    if (observer) observer(done, r);
    ++done;
    std::ostringstream line;
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    line << impl_->options.name << " ";
    if (total > 0) {
      const int width = 30;
      const int filled = static_cast<int>(width * done / total);
      line << "[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done
           << "/" << total;
    } else {
      line << done << " frames";
    }
    line << "  " << impl_->odometry.Keyframes().size() << " keyframes  "
         << static_cast<int>(1000.0 * seconds / static_cast<double>(done)) << " ms/frame";
    progress.Show(line.str());
  }
  return done;
}

void FrontendNode::ObserveWithTruth(TruthObserver* observer) {
  if (impl_->truth_observer != nullptr) impl_->odometry.RemoveObserver(impl_->truth_observer);
  impl_->truth_observer = observer;
  if (observer != nullptr) impl_->odometry.AddObserver(observer);
}

std::size_t FrontendNode::RunOnTopic(const std::atomic<bool>& stop, const FrameObserver& observer) {
  Impl& m = *impl_;
  const dds::Topic<dds::msg::RgbdFrame> topic(m.participant,
                                              m.options.node.Topic(dds::topics::kRgbd));
  const dds::Reader<dds::msg::RgbdFrame> reader(m.participant, topic);
  dds::WaitSet waitset(m.participant);
  waitset.Attach(reader, 1);
  std::size_t done = 0;
  while (!stop.load()) {
    const dds::WaitResult wait = waitset.Wait(std::chrono::milliseconds(100));
    if (wait.shutdown) break;
    if (wait.timed_out()) continue;
    // Converted first, so the loan goes back to Cyclone before the (slow) odometry runs.
    std::vector<Frame> frames;
    {
      const dds::Loan<dds::msg::RgbdFrame> loan = reader.Take(4);
      loan.ForEachValid([&](const dds::msg::RgbdFrame& message) {
        try {
          const dds::RgbdFrameRecord record = dds::FromIdl(message);
          if (record.robot == m.options.node.robot) frames.push_back(FrameFromRecord(record));
        } catch (const InputError&) {
          ++m.rejected_frame_samples;
        }
      });
    }
    for (const Frame& frame : frames) {
      if (stop.load()) break;
      const OdometryFrameResult r = Process(frame);
      if (observer) observer(done, r);
      ++done;
    }
  }
  return done;
}

bool FrontendNode::WaitForAcknowledgement(std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  const auto done = [&] {
    return m.acknowledged_keyframes >= m.keyframe_sequence &&
           m.acknowledged_constraints >= m.constraint_sequence;
  };
  const auto deadline = Clock::now() + timeout;
  dds::WaitSet waitset(m.participant);
  waitset.Attach(m.status_reader, 1);
  while (true) {
    m.TakeStatus();
    if (done()) return true;
    const auto now = Clock::now();
    if (now >= deadline) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    waitset.Wait(std::min(left, std::chrono::milliseconds(100)));
  }
}

const std::vector<FrontendFrameRecord>& FrontendNode::Frames() const { return impl_->frames; }
const std::vector<KeyframeCloud>& FrontendNode::KeyframeClouds() const { return impl_->clouds; }
std::size_t FrontendNode::RejectedFrameSamples() const { return impl_->rejected_frame_samples; }
const VisualOdometry& FrontendNode::odometry() const { return impl_->odometry; }
SequenceNumber FrontendNode::LastKeyframeSequence() const { return impl_->keyframe_sequence; }
SequenceNumber FrontendNode::LastConstraintSequence() const { return impl_->constraint_sequence; }

}  // namespace cairn::nodes
