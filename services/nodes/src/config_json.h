#pragma once
// Reading a node configuration file (node_config.h's layout): one JSON object, every key optional,
// unknown keys and values of the wrong type rejected with an InputError naming the file and the
// key ("node.json: backend.store: must be a string"). Shared by the node option readers.

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

namespace cairn::nodes::internal {

// Parses `file` as one JSON object. Throws InputError (unreadable file, syntax error, not an
// object), naming the file.
nlohmann::json LoadConfigJson(const std::filesystem::path& file);

// One JSON object of a configuration file, read key by key. `prefix` is the object's path in the
// file ("" for the top level, "backend" for the backend section), used in error messages.
class ConfigSection {
 public:
  ConfigSection(const nlohmann::json& object, std::filesystem::path file, std::string prefix);

  // Throws InputError for a key not in `known`.
  void RejectUnknownKeys(std::initializer_list<const char*> known) const;

  // Each reads `key` into `value` when present (and leaves `value` alone otherwise); throws
  // InputError when the value has the wrong type or is out of range.
  void Read(const char* key, std::string& value) const;
  void Read(const char* key, bool& value) const;
  void Read(const char* key, double& value) const;
  // Integers within [min, max].
  void Read(const char* key, std::int64_t& value, std::int64_t min, std::int64_t max) const;
  template <class Int>
  void ReadInt(const char* key, Int& value, std::int64_t min, std::int64_t max) const {
    std::int64_t v = static_cast<std::int64_t>(value);
    Read(key, v, min, max);
    value = static_cast<Int>(v);
  }

  bool Has(const char* key) const { return object_.contains(key); }
  // The sub-object `key` (an empty object when absent); throws InputError when it is not one.
  ConfigSection Section(const char* key) const;

  // "FILE: PREFIX.KEY: problem" as an InputError.
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;

 private:
  nlohmann::json object_;
  std::filesystem::path file_;
  std::string prefix_;
};

}  // namespace cairn::nodes::internal
