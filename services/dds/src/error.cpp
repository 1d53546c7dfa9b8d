#include "cairn/dds/error.h"

namespace cairn::dds {

namespace {
std::string DdsMessage(const std::string& call, dds_return_t rc, const std::string& context) {
  std::string text = call + " failed: " + dds_strretcode(rc) + " (rc " + std::to_string(rc) + ")";
  if (!context.empty()) text += ": " + context;
  return text;
}
}  // namespace

DdsError::DdsError(std::string call, dds_return_t retcode, const std::string& context)
    : std::runtime_error(DdsMessage(call, retcode, context)),
      call_(std::move(call)),
      retcode_(retcode) {}

SampleError::SampleError(std::string message, std::string field, const std::string& problem)
    : InputError(message + "." + field + ": " + problem),
      message_(std::move(message)),
      field_(std::move(field)) {}

dds_return_t Check(dds_return_t rc, const char* call, const std::string& context) {
  if (rc < 0) throw DdsError(call, rc, context);
  return rc;
}

}  // namespace cairn::dds
