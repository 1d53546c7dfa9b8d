#include "cairn/store/graph_service.h"

#include <optional>
#include <utility>

#include "cairn/graph/record_validation.h"
#include "sequence_tracker.h"

namespace cairn {
namespace {

std::string KeyName(const KeyframeKey& key) {
  return "robot " + std::to_string(key.robot) + " keyframe " + std::to_string(key.keyframe);
}

}  // namespace

const char* ToString(SampleVerdict verdict) {
  switch (verdict) {
    case SampleVerdict::kApplied:
      return "applied";
    case SampleVerdict::kDuplicate:
      return "duplicate";
    case SampleVerdict::kRejected:
      return "rejected";
  }
  return "unknown";
}

struct GraphService::Impl {
  explicit Impl(const GraphServiceOptions& o) : options(o), optimizer(o.incremental) {}

  GraphServiceOptions options;
  std::optional<GraphStore> store;
  IncrementalOptimizer3 optimizer;
  std::map<KeyframeKey, VertexId> vertex_of;
  std::map<StreamKey, internal::SequenceTracker> trackers;
  std::map<KeyframeKey, Pose3> warm_start;  // optimised poses from the store, used once
  GraphServiceCounters counters;
  std::int64_t revision = 0;
  std::int64_t stored_revision = 0;
  bool pending = false;
  bool needs_full = false;
  std::string last_error;

  std::optional<VertexId> Find(const KeyframeKey& key) const {
    const auto it = vertex_of.find(key);
    if (it == vertex_of.end()) return std::nullopt;
    return it->second;
  }

  // Creates the vertex of `key` at `estimate`, or at its stored optimised pose on a warm start.
  VertexId Create(const KeyframeKey& key, const Pose3& estimate) {
    const VertexId id = static_cast<VertexId>(vertex_of.size());
    const auto warm = warm_start.find(key);
    optimizer.AddVertex(id, warm != warm_start.end() ? warm->second : estimate);
    vertex_of.emplace(key, id);
    return id;
  }

  // "" when the sample can be applied; otherwise why not: the record's own problem
  // (graph/record_validation.h), or a rule of the service (graph_service.h).
  std::string Problem(const KeyframeRecord& k) const {
    if (k.sequence <= 0) return "sequence number " + std::to_string(k.sequence) + " is not >= 1";
    if (const auto problem = Validate(k, options.store.max_clusters)) return problem->ToString();
    return {};
  }
  std::string Problem(const ConstraintRecord& c) const {
    if (c.sequence <= 0) return "sequence number " + std::to_string(c.sequence) + " is not >= 1";
    if (c.kind == ConstraintKind::kPrior)
      return "prior constraints are not supported by this backend (no unary factors yet)";
    if (const auto problem = Validate(c)) return problem->ToString();
    if (c.information.isZero(0.0)) return "information is zero";
    if (!Find(c.from) && !Find(c.to))
      return "neither end is known (" + KeyName(c.from) + ", " + KeyName(c.to) + ")";
    return {};
  }

  // Applies a valid sample to the graph; returns whether it created a vertex.
  bool Apply(const KeyframeRecord& k) {
    const KeyframeKey key = k.key();
    if (Find(key)) return false;  // created earlier by a constraint: keep the graph's estimate
    Create(key, k.T_world_keyframe);
    needs_full = needs_full || vertex_of.size() == 1;
    return true;
  }
  bool Apply(const ConstraintRecord& c) {
    const KeyframeKey &from = c.from, &to = c.to;
    std::optional<VertexId> v_from = Find(from), v_to = Find(to);
    const bool created = !v_from || !v_to;
    if (!v_from) v_from = Create(from, optimizer.Pose(*v_to) * c.T_from_to.inverse());
    if (!v_to) v_to = Create(to, optimizer.Pose(*v_from) * c.T_from_to);
    Constraint3 constraint;
    constraint.from = *v_from;
    constraint.to = *v_to;
    constraint.T_from_to = c.T_from_to;
    constraint.information = c.information;
    constraint.kind = c.kind;
    constraint.robot = c.producer;
    optimizer.AddConstraint(constraint);
    if (c.kind == ConstraintKind::kLoop) needs_full = true;
    return created;
  }

  template <class Record>
  SampleResult Submit(const Record& record) {
    ++counters.received;
    SampleResult result;
    internal::SequenceTracker& tracker = trackers[StreamOf(record)];
    const auto arrival = tracker.Classify(record.sequence);
    if (record.sequence > 0 && arrival == internal::SequenceTracker::Arrival::kDuplicate) {
      ++counters.duplicates;
      result.verdict = SampleVerdict::kDuplicate;
      return result;
    }
    if (std::string problem = Problem(record); !problem.empty()) {
      ++counters.rejected;
      result.verdict = SampleVerdict::kRejected;
      result.reason = Describe(record) + ": " + problem;
      last_error = result.reason;
      if (record.sequence > 0) Track(tracker, record.sequence, result);  // its number is used
      return result;
    }
    if (store) {
      if (Append(record) == AppendStatus::kDuplicate) {  // stored by an earlier run
        Track(tracker, record.sequence, result);
        ++counters.duplicates;
        result.verdict = SampleVerdict::kDuplicate;
        return result;
      }
    }
    result.created_vertex = Apply(record);
    pending = true;
    ++counters.applied;
    Track(tracker, record.sequence, result);
    return result;
  }

  AppendStatus Append(const KeyframeRecord& k) { return store->AppendKeyframe(k); }
  AppendStatus Append(const ConstraintRecord& c) { return store->AppendConstraint(c); }

  void Track(internal::SequenceTracker& tracker, SequenceNumber sequence, SampleResult& result) {
    result.closed_gap =
        tracker.Classify(sequence) == internal::SequenceTracker::Arrival::kClosesGap;
    result.gap_opened = tracker.Record(sequence);
    counters.gaps += result.gap_opened;
    counters.gaps_closed += result.closed_gap ? 1 : 0;
  }

  // Replays the store's records (no second write), warm-started from its optimised poses.
  void Replay() {
    GraphStoreContents contents = store->Load();
    for (const OptimizedPose& p : contents.optimized.poses)
      warm_start.emplace(KeyframeKey{p.robot, p.keyframe}, p.T_world_keyframe);
    revision = stored_revision = contents.optimized.revision;
    for (const GraphRecord& record : contents.records) {
      std::visit(
          [&](const auto& r) {
            SampleResult ignored;
            internal::SequenceTracker& tracker = trackers[StreamOf(record)];
            if (std::string problem = Problem(r); !problem.empty()) {
              ++counters.replay_failures;
              last_error = "stored " + Describe(r) + " does not apply: " + problem;
            } else {
              Apply(r);
              ++counters.replayed;
            }
            Track(tracker, r.sequence, ignored);
          },
          record);
    }
    warm_start.clear();
    counters.gaps_closed = 0;  // gaps of earlier runs stay counted in `gaps`
    pending = needs_full = !contents.records.empty();
  }
};

GraphService::GraphService(const GraphServiceOptions& options)
    : impl_(std::make_unique<Impl>(options)) {
  if (!options.store_file.empty()) {
    impl_->store.emplace(options.store_file, options.store);
    impl_->Replay();
  }
}

GraphService::~GraphService() = default;

SampleResult GraphService::Submit(const KeyframeRecord& keyframe) {
  return impl_->Submit(keyframe);
}
SampleResult GraphService::Submit(const ConstraintRecord& constraint) {
  return impl_->Submit(constraint);
}

SampleResult GraphService::Reject(const StreamKey& stream, SequenceNumber sequence,
                                  const std::string& reason) {
  Impl& s = *impl_;
  ++s.counters.received;
  SampleResult result;
  internal::SequenceTracker& tracker = s.trackers[stream];
  if (sequence > 0 &&
      tracker.Classify(sequence) == internal::SequenceTracker::Arrival::kDuplicate) {
    ++s.counters.duplicates;
    result.verdict = SampleVerdict::kDuplicate;
    return result;
  }
  ++s.counters.rejected;
  result.verdict = SampleVerdict::kRejected;
  result.reason = reason;
  s.last_error = reason;
  if (sequence > 0) s.Track(tracker, sequence, result);
  return result;
}

bool GraphService::HasPendingChanges() const { return impl_->pending; }

UpdateMode GraphService::SuggestedUpdateMode() const {
  return impl_->needs_full ? UpdateMode::kFull : UpdateMode::kLocal;
}

UpdateSummary GraphService::Update(std::optional<UpdateMode> mode) {
  Impl& s = *impl_;
  if (!mode && !s.pending) return UpdateSummary{};
  const UpdateMode chosen = mode.value_or(SuggestedUpdateMode());
  UpdateSummary summary = s.optimizer.Update(chosen);
  s.pending = false;
  if (chosen == UpdateMode::kFull) s.needs_full = false;
  if (summary.free_poses > 0) ++s.revision;
  if (s.store && s.revision - s.stored_revision >= s.options.store_poses_every) Checkpoint();
  return summary;
}

OptimizedPoses GraphService::Poses() const {
  OptimizedPoses out;
  out.revision = impl_->revision;
  out.poses.reserve(impl_->vertex_of.size());
  for (const auto& [key, vertex] : impl_->vertex_of) {
    OptimizedPose p;
    p.robot = key.robot;
    p.keyframe = key.keyframe;
    p.T_world_keyframe = impl_->optimizer.Pose(vertex);
    p.revision = impl_->revision;
    out.poses.push_back(p);
  }
  return out;
}

void GraphService::Checkpoint() {
  Impl& s = *impl_;
  if (!s.store || s.revision <= s.stored_revision) return;
  s.store->StoreOptimizedPoses(s.revision, Poses().poses);
  s.stored_revision = s.revision;
}

GraphServiceStatus GraphService::Status() const {
  GraphServiceStatus status;
  status.counters = impl_->counters;
  for (const auto& [stream, tracker] : impl_->trackers)
    if (tracker.contiguous() > 0) status.acknowledged[stream] = tracker.contiguous();
  status.revision = impl_->revision;
  status.keyframes = impl_->optimizer.NumVertices();
  status.constraints = impl_->optimizer.NumConstraints();
  status.last_error = impl_->last_error;
  return status;
}

PoseGraph3 GraphService::Graph() const { return impl_->optimizer.Graph(); }

std::optional<VertexId> GraphService::VertexOf(RobotId robot, VertexId keyframe) const {
  return impl_->Find({robot, keyframe});
}

}  // namespace cairn
