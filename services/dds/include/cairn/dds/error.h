#pragma once
// Errors raised by the DDS layer. Nothing in cairn::dds exits or aborts: every failing dds_* call
// throws DdsError, and a malformed sample throws SampleError when it is converted (conversions.h).

#include <stdexcept>
#include <string>

#include <dds/dds.h>

#include "cairn/graph/error.h"

namespace cairn::dds {

// A dds_* call failed. what() reads "CALL failed: RETCODE_TEXT (rc N)[: context]".
class DdsError : public std::runtime_error {
 public:
  DdsError(std::string call, dds_return_t retcode, const std::string& context = "");
  const std::string& call() const { return call_; }
  dds_return_t retcode() const { return retcode_; }

 private:
  std::string call_;
  dds_return_t retcode_;
};

// A received sample is malformed. field() names the offending field in the IDL's spelling
// ("pose_from_to.orientation", "clusters[3].extent"); what() reads "MESSAGE.FIELD: problem".
class SampleError : public InputError {
 public:
  SampleError(std::string message, std::string field, const std::string& problem);
  const std::string& message_type() const { return message_; }
  const std::string& field() const { return field_; }

 private:
  std::string message_;
  std::string field_;
};

// Returns `rc` if it is not negative, else throws DdsError naming `call`.
dds_return_t Check(dds_return_t rc, const char* call, const std::string& context = "");

}  // namespace cairn::dds
