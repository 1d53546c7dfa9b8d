#pragma once
// QoS policies of Cairn's topics (../shared/ARCHITECTURE.md, topic table), as RAII objects.
//
// Each profile is used for both the writer and the readers of its topic (and the topic itself),
// so the two ends always match. Two Cyclone specifics (../shared/notes/dds.md):
//  - transient-local history depth comes from the durability_service QoS, not the history QoS, so
//    the transient-local profiles set durability_service history to the topic's history
//    (what rmw_cyclonedds does too);
//  - a writer's max_blocking_time defaults to 100 ms, after which dds_write fails with TIMEOUT on
//    a full keep-all history: every reliable profile sets it explicitly (kMaxBlocking).
// Autodispose is off (as in rmw_cyclonedds): unregistering a writer does not dispose its data.

#include <cstdint>

#include <dds/dds.h>

namespace cairn::dds {

// Owner of a dds_qos_t. Move-only.
class Qos {
 public:
  Qos();  // Cyclone's defaults (all policies unset)
  ~Qos();
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;

  const dds_qos_t* get() const { return qos_; }
  dds_qos_t* get() { return qos_; }

  // Builders; each returns *this. max_blocking: nanoseconds (dds_duration_t, DDS_SECS/DDS_MSECS),
  // >= 0; depth: samples, >= 1.
  Qos& Reliable(dds_duration_t max_blocking);
  Qos& BestEffort();
  Qos& KeepLast(std::int32_t depth);
  Qos& KeepAll();
  Qos& Volatile();
  // Transient-local durability; late joiners get the history below from durability_service.
  Qos& TransientLocal();
  Qos& DurabilityServiceKeepLast(std::int32_t depth);
  Qos& DurabilityServiceKeepAll();

 private:
  dds_qos_t* qos_;
};

// How long a reliable writer may block in dds_write on a full history before it fails (10 s).
inline constexpr dds_duration_t kMaxBlocking = DDS_SECS(10);

// rt/cairn/rgbd: reliable, keep-last 2, volatile. A late or slow reader gets the newest frames
// only. A best-effort reader (ROS 2 sensor_data profile) also matches this writer.
Qos RgbdQos();
// rt/cairn/keyframes: reliable, keep-all, transient-local (durability service keep-all), like
// the constraints: a backend that (re)joins late still gets every keyframe of a running frontend,
// and none is lost between a writer matching the reader and the reader matching the writer.
Qos KeyframesQos();
// rt/cairn/constraints: reliable, keep-all, transient-local (durability_service keep-all): a
// backend that starts late or restarts receives every constraint the writer still holds.
Qos ConstraintsQos();
// rt/cairn/optimized_poses: reliable, keep-last 1, transient-local (durability_service
// keep-last 1): a late subscriber gets the latest estimate at once.
Qos OptimizedPosesQos();
// rt/cairn/status: reliable, keep-last 1, volatile.
Qos StatusQos();

}  // namespace cairn::dds
