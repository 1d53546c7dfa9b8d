#include "cairn/dds/qos.h"

#include <new>
#include <utility>

namespace cairn::dds {

Qos::Qos() : qos_(dds_create_qos()) {
  if (qos_ == nullptr) throw std::bad_alloc();
}

Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}

Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}

Qos& Qos::operator=(Qos&& other) noexcept {
  if (this != &other) {
    if (qos_ != nullptr) dds_delete_qos(qos_);
    qos_ = std::exchange(other.qos_, nullptr);
  }
  return *this;
}

Qos& Qos::Reliable(dds_duration_t max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, max_blocking);
  return *this;
}

Qos& Qos::BestEffort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}

Qos& Qos::KeepLast(std::int32_t depth) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}

Qos& Qos::KeepAll() {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return *this;
}

Qos& Qos::Volatile() {
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  return *this;
}

Qos& Qos::TransientLocal() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}

Qos& Qos::DurabilityServiceKeepLast(std::int32_t depth) {
  dds_qset_durability_service(qos_, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return *this;
}

Qos& Qos::DurabilityServiceKeepAll() {
  dds_qset_durability_service(qos_, 0, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return *this;
}

namespace {
// What every Cairn profile shares: reliable with a bounded block, no autodispose.
Qos Base() {
  Qos qos;
  qos.Reliable(kMaxBlocking);
  dds_qset_writer_data_lifecycle(qos.get(), false);
  return qos;
}
}  // namespace

Qos RgbdQos() {
  Qos qos = Base();
  qos.KeepLast(2).Volatile();
  return qos;
}

Qos KeyframesQos() {
  Qos qos = Base();
  qos.KeepAll().TransientLocal().DurabilityServiceKeepAll();
  return qos;
}

Qos ConstraintsQos() {
  Qos qos = Base();
  qos.KeepAll().TransientLocal().DurabilityServiceKeepAll();
  return qos;
}

Qos OptimizedPosesQos() {
  Qos qos = Base();
  qos.KeepLast(1).TransientLocal().DurabilityServiceKeepLast(1);
  return qos;
}

Qos StatusQos() {
  Qos qos = Base();
  qos.KeepLast(1).Volatile();
  return qos;
}

}  // namespace cairn::dds
