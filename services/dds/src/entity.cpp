#include "cairn/dds/entity.h"

#include <utility>

namespace cairn::dds {

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) reset(other.release());
  return *this;
}

dds_entity_t Entity::release() { return std::exchange(handle_, 0); }

void Entity::reset(dds_entity_t handle) {
  // The return code is ignored on purpose: a handle whose parent was deleted first is already
  // gone, and a destructor has nobody to report to.
  if (handle_ > 0) dds_delete(handle_);
  handle_ = handle;
}

}  // namespace cairn::dds
