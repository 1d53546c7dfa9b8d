#pragma once
// Sequence-number bookkeeping of one stream (graph_service.h): duplicates, gaps and late samples.
// Internal to the backend.

#include <algorithm>
#include <cstdint>
#include <set>

#include "cairn/store/graph_store.h"

namespace cairn::internal {

class SequenceTracker {
 public:
  enum class Arrival { kNext, kOpensGap, kClosesGap, kDuplicate };

  // Classifies `sequence` without recording it.
  Arrival Classify(SequenceNumber sequence) const {
    if (sequence == last_ + 1) return Arrival::kNext;
    if (sequence > last_ + 1) return Arrival::kOpensGap;
    return missing_.count(sequence) ? Arrival::kClosesGap : Arrival::kDuplicate;
  }

  // Records an applied sample; returns how many numbers it skipped (0 unless it opens a gap).
  std::int64_t Record(SequenceNumber sequence) {
    switch (Classify(sequence)) {
      case Arrival::kNext:
        last_ = sequence;
        return 0;
      case Arrival::kOpensGap: {
        const std::int64_t skipped = sequence - last_ - 1;
        // Remember the missing numbers so a late arrival is not taken for a duplicate; a huge jump
        // (a restarted producer, a corrupt number) is counted but only the last kMaxRemembered
        // numbers before it are remembered.
        const SequenceNumber first = std::max(last_ + 1, sequence - kMaxRemembered);
        for (SequenceNumber s = first; s < sequence; ++s) missing_.insert(s);
        last_ = sequence;
        return skipped;
      }
      case Arrival::kClosesGap:
        missing_.erase(sequence);
        return 0;
      case Arrival::kDuplicate:
        return 0;
    }
    return 0;
  }

  SequenceNumber last() const { return last_; }
  // The largest number up to which every number has arrived (what the service acknowledges).
  SequenceNumber contiguous() const { return missing_.empty() ? last_ : *missing_.begin() - 1; }
  std::size_t missing() const { return missing_.size(); }

 private:
  static constexpr std::int64_t kMaxRemembered = 4096;
  SequenceNumber last_ = 0;  // sequence numbers start at 1
  std::set<SequenceNumber> missing_;
};

}  // namespace cairn::internal
