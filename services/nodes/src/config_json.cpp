#include "config_json.h"

#include <fstream>
#include <sstream>

#include "cairn/graph/error.h"

namespace cairn::nodes::internal {

nlohmann::json LoadConfigJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open the node configuration");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw InputError(file.string() + ": must be a JSON object");
  return j;
}

ConfigSection::ConfigSection(const nlohmann::json& object, std::filesystem::path file,
                             std::string prefix)
    : object_(object), file_(std::move(file)), prefix_(std::move(prefix)) {}

void ConfigSection::Fail(const std::string& key, const std::string& problem) const {
  throw InputError(file_.string() + ": " + (prefix_.empty() ? key : prefix_ + "." + key) + ": " +
                   problem);
}

void ConfigSection::RejectUnknownKeys(std::initializer_list<const char*> known) const {
  for (const auto& item : object_.items()) {
    bool found = false;
    for (const char* k : known) found = found || item.key() == k;
    if (!found) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      Fail(item.key(), "unknown key (known: " + list + ")");
    }
  }
}

void ConfigSection::Read(const char* key, std::string& value) const {
  if (!Has(key)) return;
  const nlohmann::json& v = object_.at(key);
  if (!v.is_string()) Fail(key, "must be a string");
  value = v.get<std::string>();
}

void ConfigSection::Read(const char* key, bool& value) const {
  if (!Has(key)) return;
  const nlohmann::json& v = object_.at(key);
  if (!v.is_boolean()) Fail(key, "must be true or false");
  value = v.get<bool>();
}

void ConfigSection::Read(const char* key, double& value) const {
  if (!Has(key)) return;
  const nlohmann::json& v = object_.at(key);
  if (!v.is_number()) Fail(key, "must be a number");
  value = v.get<double>();
}

void ConfigSection::Read(const char* key, std::int64_t& value, std::int64_t min,
                         std::int64_t max) const {
  if (!Has(key)) return;
  const nlohmann::json& v = object_.at(key);
  if (!v.is_number_integer()) Fail(key, "must be an integer");
  const std::string range = "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(max))
    Fail(key, range);
  const std::int64_t n = v.get<std::int64_t>();
  if (n < min || n > max) Fail(key, range);
  value = n;
}

ConfigSection ConfigSection::Section(const char* key) const {
  const std::string path = prefix_.empty() ? key : prefix_ + "." + key;
  if (!Has(key)) return ConfigSection(nlohmann::json::object(), file_, path);
  const nlohmann::json& v = object_.at(key);
  if (!v.is_object()) Fail(key, "must be a JSON object");
  return ConfigSection(v, file_, path);
}

}  // namespace cairn::nodes::internal
