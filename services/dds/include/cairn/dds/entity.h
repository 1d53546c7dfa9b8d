#pragma once
// Owner of one Cyclone DDS entity handle (participant, topic, reader, writer, condition, waitset).

#include <dds/dds.h>

namespace cairn::dds {

// Move-only; deletes the entity (and so all its children) on destruction. Deleting a child whose
// parent was deleted first is harmless (Cyclone reports the handle as already deleted; ignored).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(other.release()) {}
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  dds_entity_t release();
  void reset(dds_entity_t handle = 0);

 private:
  dds_entity_t handle_ = 0;
};

}  // namespace cairn::dds
