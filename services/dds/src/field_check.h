#pragma once
// Validation helpers shared by the FromIdl conversions (conversions.h): each check throws
// SampleError naming the message and the field.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/dds/error.h"
#include "cairn/dds/messages.h"
#include "cairn/dds/records.h"
#include "cairn/graph/record_validation.h"

namespace cairn::dds::internal {

// A record's field (RecordProblem::field) in the IDL's spelling: T_world_keyframe ->
// pose_world_keyframe, T_from_to -> pose_from_to, translation -> position, rotation ->
// orientation, to -> to_keyframe_id; other parts are spelt alike.
std::string IdlField(const std::string& record_field);

class FieldCheck {
 public:
  explicit FieldCheck(const char* message) : message_(message) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    throw SampleError(message_, field, problem);
  }
  double Finite(double value, const std::string& field) const;
  Header HeaderFrom(const msg::Header& header) const;
  // A uint64 sequence number as Cairn's SequenceNumber (int64); fails above 2^63 - 1.
  SequenceNumber Sequence(std::uint64_t value, const std::string& field) const;
  // The elements of a received sequence; fails if it claims elements but has no buffer.
  template <class Sequence>
  auto Elements(const Sequence& s, const std::string& field) const -> decltype(s._buffer) {
    if (s._length > 0 && s._buffer == nullptr) Fail(field, "sequence without a buffer");
    return s._buffer;
  }
  // Fails for a record's problem (graph/record_validation.h's Validate), naming its field in the
  // IDL's spelling (IdlField).
  void Check(const std::optional<RecordProblem>& problem) const {
    if (problem) Fail(IdlField(problem->field), problem->problem);
  }
  const char* message() const { return message_; }

 private:
  const char* message_;
};

// A C string from a sample; null (never sent by Cyclone, but cheap to guard) reads as "".
inline std::string String(const char* text) { return text != nullptr ? text : ""; }
// A C string pointing into `text` (borrowed; the IDL's char* is never written through).
inline char* Borrow(const std::string& text) { return const_cast<char*>(text.c_str()); }

// An IDL sequence pointing into `elements` (borrowed, _release false: Cyclone never frees it).
template <class Sequence, class T>
Sequence BorrowSequence(const std::vector<T>& elements) {
  Sequence s{};
  s._maximum = s._length = static_cast<std::uint32_t>(elements.size());
  s._buffer = const_cast<T*>(elements.data());
  s._release = false;
  return s;
}

msg::Header HeaderToIdl(const Header& header);  // borrows header.frame_id
// A header from a record's stamp (seconds) and a static frame id.
msg::Header HeaderToIdl(double stamp_seconds, const char* frame_id);
msg::Point PointToIdl(const Eigen::Vector3d& p);
msg::Vector3 Vector3ToIdl(const Eigen::Vector3d& v);
inline Eigen::Vector3d FromIdl(const msg::Point& p) { return {p.x, p.y, p.z}; }
inline Eigen::Vector3d FromIdl(const msg::Vector3& v) { return {v.x, v.y, v.z}; }
// The pose as sent, quaternion not normalised (checked by ValidatePose, then normalised).
Pose3 UncheckedPoseFromIdl(const msg::Pose& pose);

}  // namespace cairn::dds::internal
