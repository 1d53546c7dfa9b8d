#pragma once
// A typed DDS data reader that takes samples on loan.

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <dds/dds.h>

#include "cairn/dds/entity.h"
#include "cairn/dds/error.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/qos.h"
#include "cairn/dds/topic.h"
#include "cairn/dds/wait.h"

namespace cairn::dds {

// Samples taken from a reader, still in Cyclone's memory; returned to the reader when the Loan
// is destroyed. Move-only. Entries whose info().valid_data is false carry only a state change
// (an instance disposed or without writers) and no sample.
template <class Msg>
class Loan {
 public:
  Loan() = default;
  Loan(dds_entity_t reader, std::vector<void*> buffers, std::vector<dds_sample_info_t> infos,
       std::size_t count)
      : reader_(reader), buffers_(std::move(buffers)), infos_(std::move(infos)), count_(count) {}
  ~Loan() { ReturnLoan(); }
  Loan(Loan&& other) noexcept
      : reader_(std::exchange(other.reader_, 0)),
        buffers_(std::move(other.buffers_)),
        infos_(std::move(other.infos_)),
        count_(std::exchange(other.count_, 0)) {}
  Loan& operator=(Loan&& other) noexcept {
    if (this != &other) {
      ReturnLoan();
      reader_ = std::exchange(other.reader_, 0);
      buffers_ = std::move(other.buffers_);
      infos_ = std::move(other.infos_);
      count_ = std::exchange(other.count_, 0);
    }
    return *this;
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool valid(std::size_t i) const { return infos_[i].valid_data; }
  const dds_sample_info_t& info(std::size_t i) const { return infos_[i]; }
  // Precondition: valid(i).
  const Msg& operator[](std::size_t i) const { return *static_cast<const Msg*>(buffers_[i]); }

  // Calls f(sample) for each entry with valid data, in order.
  template <class F>
  void ForEachValid(F&& f) const {
    for (std::size_t i = 0; i < count_; ++i)
      if (valid(i)) f((*this)[i]);
  }

 private:
  void ReturnLoan() noexcept {
    // A failure here (the reader already deleted) leaves nothing to clean up.
    if (count_ > 0) dds_return_loan(reader_, buffers_.data(), static_cast<int32_t>(count_));
    count_ = 0;
  }

  dds_entity_t reader_ = 0;
  std::vector<void*> buffers_;
  std::vector<dds_sample_info_t> infos_;
  std::size_t count_ = 0;
};

template <class Msg>
class Reader {
 public:
  // A reader on `topic` with `qos` (default: the topic's profile, MessageTraits<Msg>::Qos();
  // Cyclone's reader default would be best-effort). Also creates a read condition on every
  // sample state, for WaitSet::Attach.
  Reader(const Participant& participant, const Topic<Msg>& topic,
         const Qos& qos = MessageTraits<Msg>::Qos())
      : topic_name_(topic.name()),
        reader_(Check(dds_create_reader(participant.get(), topic.get(), qos.get(), nullptr),
                      "dds_create_reader", topic.name())),
        condition_(Check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE),
                         "dds_create_readcondition", topic.name())) {}

  // Takes up to `max_samples` samples (removing them from the reader) without copying them.
  // Returns an empty Loan when none is available; never blocks.
  Loan<Msg> Take(std::uint32_t max_samples = 64) const {
    // Null buffers: Cyclone lends its own. Cyclone 0.10 keeps that loan on the reader and, when
    // it is larger than this request (an earlier Take asked for more), fills in one pointer per
    // sample of the whole loan, so the pointer array must be as long as the largest request yet.
    loan_capacity_ = std::max(loan_capacity_, max_samples);
    std::vector<void*> buffers(loan_capacity_, nullptr);
    std::vector<dds_sample_info_t> infos(max_samples);
    const dds_return_t n =
        Check(dds_take(reader_.get(), buffers.data(), infos.data(), max_samples, max_samples),
              "dds_take", topic_name_);
    return Loan<Msg>(reader_.get(), std::move(buffers), std::move(infos),
                     static_cast<std::size_t>(n));
  }

  // Writers currently matched.
  std::uint32_t MatchedWriters() const {
    dds_subscription_matched_status_t status{};
    Check(dds_get_subscription_matched_status(reader_.get(), &status),
          "dds_get_subscription_matched_status", topic_name_);
    return status.current_count;
  }

  // Waits until at least `count` writers are matched; false on timeout.
  bool WaitForWriters(std::uint32_t count, std::chrono::milliseconds timeout) const {
    return PollUntil([&] { return MatchedWriters() >= count; }, timeout);
  }

  // How often a writer was found with the same topic but incompatible QoS or type (with type
  // information, a type of the same name but a different layout shows up here).
  std::uint32_t IncompatibleQosCount() const {
    dds_requested_incompatible_qos_status_t status{};
    Check(dds_get_requested_incompatible_qos_status(reader_.get(), &status),
          "dds_get_requested_incompatible_qos_status", topic_name_);
    return status.total_count;
  }

  dds_entity_t get() const { return reader_.get(); }
  // Triggered while the reader holds any sample; what WaitSet::Attach attaches.
  dds_entity_t condition() const { return condition_.get(); }

 private:
  std::string topic_name_;
  Entity reader_;
  Entity condition_;
  mutable std::uint32_t loan_capacity_ = 0;  // the largest Take so far (see Take)
};

}  // namespace cairn::dds
