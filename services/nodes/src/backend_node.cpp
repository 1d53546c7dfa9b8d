#include "cairn/nodes/backend_node.h"

#include <algorithm>
#include <mutex>
#include <optional>
#include <utility>

#include "backend_samples.h"
#include "backend_status.h"
#include "cairn/dds/conversions.h"
#include "cairn/dds/error.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/reader.h"
#include "cairn/dds/topic.h"
#include "cairn/dds/waitset.h"
#include "cairn/dds/writer.h"

namespace cairn::nodes {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr dds_attach_t kKeyframesId = 1;
constexpr dds_attach_t kConstraintsId = 2;
constexpr milliseconds kRunPoll(100);  // Run() checks its stop flag at least this often

}  // namespace

struct BackendNode::Impl {
  explicit Impl(const BackendNodeOptions& o)
      : options(o),
        participant(o.node.domain, o.node.cyclone_config),
        keyframe_topic(participant, o.node.Topic(dds::topics::kKeyframes)),
        constraint_topic(participant, o.node.Topic(dds::topics::kConstraints)),
        poses_topic(participant, o.node.Topic(dds::topics::kOptimizedPoses)),
        status_topic(participant, o.node.Topic(dds::topics::kStatus)),
        keyframes(participant, keyframe_topic),
        constraints(participant, constraint_topic),
        poses_writer(participant, poses_topic),
        status_writer(participant, status_topic),
        waitset(participant),
        service(o.service) {
    waitset.Attach(keyframes, kKeyframesId);
    waitset.Attach(constraints, kConstraintsId);
    last_error = service.Status().last_error;  // a replay failure, if any
  }

  BackendNodeOptions options;
  dds::Participant participant;  // first: deleted last, with every entity below
  dds::Topic<dds::msg::Keyframe> keyframe_topic;
  dds::Topic<dds::msg::Constraint> constraint_topic;
  dds::Topic<dds::msg::OptimizedPoses> poses_topic;
  dds::Topic<dds::msg::NodeStatus> status_topic;
  dds::Reader<dds::msg::Keyframe> keyframes;
  dds::Reader<dds::msg::Constraint> constraints;
  dds::Writer<dds::msg::OptimizedPoses> poses_writer;
  dds::Writer<dds::msg::NodeStatus> status_writer;
  dds::WaitSet waitset;
  GraphService service;

  bool store_failed = false;
  std::string last_error;
  std::optional<Clock::time_point> last_problem;
  Clock::time_point last_status_time{};
  std::int64_t published_revision = -1;
  mutable std::mutex status_mutex;  // guards last_status (LastStatus may be called from anywhere)
  dds::NodeStatusRecord last_status;

  void Problem(std::string message) {
    last_error = std::move(message);
    last_problem = Clock::now();
  }

  void FailStore(const StoreError& e) {
    if (!store_failed) {
      // No more samples are taken: the readers keep them (unacknowledged) for a restarted node.
      waitset.Detach(keyframes.condition());
      waitset.Detach(constraints.condition());
    }
    store_failed = true;
    Problem(std::string("store failed, no longer applying samples: ") + e.what());
  }

  // Hands one message to the service; false when the store failed (stop the batch).
  template <class Msg>
  bool Handle(const Msg& message, SpinReport& report) {
    ++report.samples;
    auto intake = internal::TakeIn(message);
    report.malformed += intake.malformed ? 1 : 0;
    try {
      const SampleResult result =
          intake.malformed ? service.Reject(intake.stream, intake.sequence, intake.problem)
                           : service.Submit(intake.record);
      if (result.verdict == SampleVerdict::kRejected) {
        ++report.rejected;
        Problem(result.reason);
      }
    } catch (const StoreError& e) {
      FailStore(e);
      return false;
    } catch (const std::exception& e) {  // not expected (Submit never throws for bad samples)
      Problem(std::string("sample not applied: ") + e.what());
    }
    return true;
  }

  // Keyframes first, then constraints, at most max_batch samples in all.
  void TakeBatch(SpinReport& report) {
    const std::size_t budget = std::max<std::size_t>(1, options.max_batch);
    const auto keyframe_loan = keyframes.Take(static_cast<std::uint32_t>(budget));
    for (std::size_t i = 0; i < keyframe_loan.size(); ++i)
      if (keyframe_loan.valid(i) && !Handle(keyframe_loan[i], report)) return;
    if (keyframe_loan.size() >= budget) return;
    const auto constraint_loan =
        constraints.Take(static_cast<std::uint32_t>(budget - keyframe_loan.size()));
    for (std::size_t i = 0; i < constraint_loan.size(); ++i)
      if (constraint_loan.valid(i) && !Handle(constraint_loan[i], report)) return;
  }

  void Update(SpinReport& report) {
    try {
      report.update = service.Update();
      report.updated = true;
      if (!report.update.usable)
        Problem(std::string("update not usable: ") + ToString(report.update.termination));
    } catch (const StoreError& e) {  // the periodic checkpoint of the poses
      FailStore(e);
    } catch (const std::exception& e) {
      Problem(std::string("update failed: ") + e.what());
    }
  }

  // Publishes the poses when the revision changed and there are any; returns their revision.
  std::int64_t PublishPoses() {
    if (service.Status().revision == published_revision) return 0;
    const OptimizedPoses poses = service.Poses();
    if (poses.poses.empty()) return 0;
    try {
      const dds::OptimizedPosesRecord record = internal::PosesRecord(poses);
      const auto out = dds::ToIdl(record);
      poses_writer.Write(out.msg);
      published_revision = poses.revision;
      return poses.revision;
    } catch (const dds::DdsError& e) {
      Problem(std::string("publishing the poses failed: ") + e.what());
      return 0;
    }
  }

  void PublishStatus() {
    const Clock::time_point now = Clock::now();
    dds::NodeStatusRecord record = internal::StatusRecord(
        service.Status(), options.name,
        internal::HealthOf(store_failed, last_problem, options.warn_period, now), last_error);
    try {
      const auto out = dds::ToIdl(record);
      status_writer.Write(out.msg);
    } catch (const dds::DdsError& e) {
      Problem(std::string("publishing the status failed: ") + e.what());
    }
    last_status_time = now;
    const std::lock_guard<std::mutex> lock(status_mutex);
    last_status = std::move(record);
  }

  SpinReport SpinOnce(milliseconds timeout) {
    SpinReport report;
    const milliseconds until_status = std::chrono::duration_cast<milliseconds>(
        last_status_time + options.status_period - Clock::now());
    waitset.Wait(std::clamp(until_status, milliseconds(0), std::max(timeout, milliseconds(0))));
    if (!store_failed) TakeBatch(report);
    if (!store_failed && service.HasPendingChanges()) Update(report);
    report.published_revision = PublishPoses();
    if (report.samples > 0 || report.published_revision > 0 ||
        Clock::now() >= last_status_time + options.status_period)
      PublishStatus();
    report.store_failed = store_failed;
    return report;
  }
};

BackendNode::BackendNode(const BackendNodeOptions& options)
    : impl_(std::make_unique<Impl>(options)) {
  impl_->PublishPoses();
  impl_->PublishStatus();
}

BackendNode::~BackendNode() = default;

SpinReport BackendNode::SpinOnce(std::chrono::milliseconds timeout) {
  return impl_->SpinOnce(timeout);
}

void BackendNode::Run(const std::atomic<bool>& stop,
                      const std::function<void(const SpinReport&)>& on_spin) {
  while (!stop.load() && !impl_->waitset.ShutdownRequested()) {
    const SpinReport report = impl_->SpinOnce(kRunPoll);
    if (on_spin) on_spin(report);
  }
  if (!impl_->store_failed) {
    try {
      impl_->service.Checkpoint();
    } catch (const StoreError& e) {
      impl_->FailStore(e);
    }
  }
  impl_->PublishStatus();
}

void BackendNode::Wake() { impl_->waitset.RequestShutdown(); }

GraphServiceStatus BackendNode::Status() const { return impl_->service.Status(); }

dds::NodeStatusRecord BackendNode::LastStatus() const {
  const std::lock_guard<std::mutex> lock(impl_->status_mutex);
  return impl_->last_status;
}

OptimizedPoses BackendNode::Poses() const { return impl_->service.Poses(); }

const GraphService& BackendNode::service() const { return impl_->service; }

}  // namespace cairn::nodes
