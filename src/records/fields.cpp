#include "records/fields.hpp"

#include "core/errors.hpp"

namespace graspcell::records {
using nlohmann::json;

void Fields::fail(const std::string& path, const std::string& message) const {
  throw InputError(source_.file, source_.line, path, message);
}

const json* Fields::find(const json& object, const std::string& key) const {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const json& Fields::get(const json& object, const std::string& key, const std::string& path) const {
  const json* v = find(object, key);
  if (v == nullptr) fail(path, "missing field");
  return *v;
}

std::string Fields::string(const json& object, const std::string& key, const std::string& path) const {
  const json& v = get(object, key, path);
  if (!v.is_string()) fail(path, "expected a string, got " + v.dump());
  return v.get<std::string>();
}

std::string Fields::id(const json& object, const std::string& key, const std::string& path) const {
  const json& v = get(object, key, path);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  fail(path, "expected a string or an integer, got " + v.dump());
}

bool Fields::boolean(const json& object, const std::string& key, const std::string& path,
                     std::optional<bool> dflt) const {
  const json* v = find(object, key);
  if (v == nullptr && dflt) return *dflt;
  if (v == nullptr) fail(path, "missing field");
  if (!v->is_boolean()) fail(path, "expected true or false, got " + v->dump());
  return v->get<bool>();
}

double Fields::number(const json& object, const std::string& key, const std::string& path,
                      std::optional<double> dflt, double null_value) const {
  const json* v = find(object, key);
  if (v == nullptr && dflt) return *dflt;
  if (v == nullptr) fail(path, "missing field");
  if (v->is_null()) return null_value;
  if (!v->is_number()) fail(path, "expected a number, got " + v->dump());
  return v->get<double>();
}

long long Fields::integer(const json& object, const std::string& key, const std::string& path,
                          std::optional<long long> dflt) const {
  const json* v = find(object, key);
  if (v == nullptr && dflt) return *dflt;
  if (v == nullptr) fail(path, "missing field");
  if (!v->is_number_integer()) fail(path, "expected an integer, got " + v->dump());
  return v->get<long long>();
}

std::optional<double> Fields::optional_number(const json& object, const std::string& key,
                                              const std::string& path) const {
  const json* v = find(object, key);
  if (v == nullptr || v->is_null()) return std::nullopt;
  return number(object, key, path, std::nullopt);
}

std::optional<long long> Fields::optional_integer(const json& object, const std::string& key,
                                                  const std::string& path) const {
  const json* v = find(object, key);
  if (v == nullptr || v->is_null()) return std::nullopt;
  return integer(object, key, path, std::nullopt);
}

std::vector<std::string> Fields::strings(const json& object, const std::string& key, const std::string& path) const {
  const json& v = get(object, key, path);
  if (!v.is_array()) fail(path, "expected a list of strings, got " + v.dump());
  std::vector<std::string> items;
  for (const json& s : v) {
    if (!s.is_string()) fail(path, "expected a list of strings, got " + v.dump());
    items.push_back(s.get<std::string>());
  }
  return items;
}

std::map<std::string, double> Fields::numbers(const json& object, const std::string& path) const {
  if (!object.is_object()) fail(path, "expected an object of numbers, got " + object.dump());
  std::map<std::string, double> values;
  for (const auto& item : object.items()) values[item.key()] = number(object, item.key(), path + "." + item.key(), std::nullopt);
  return values;
}

std::optional<std::string> Fields::optional_string(const json& object, const std::string& key,
                                                   const std::string& path) const {
  const json* v = find(object, key);
  if (v == nullptr || v->is_null()) return std::nullopt;
  if (!v->is_string()) fail(path, "expected a string or null, got " + v->dump());
  return v->get<std::string>();
}

std::optional<LiftFailure> Fields::lift_failure(const json& object, const std::string& key,
                                                const std::string& path) const {
  const std::optional<std::string> text = optional_string(object, key, path);
  if (!text) return std::nullopt;
  const std::optional<LiftFailure> failure = lift_failure_from_name(*text);
  if (!failure) fail(path, "unknown lift failure \"" + *text + "\" (docs/physics.md)");
  return failure;
}

std::optional<Elimination> Fields::elimination(const json& object, const std::string& key,
                                               const std::string& path) const {
  const std::optional<std::string> text = optional_string(object, key, path);
  if (!text) return std::nullopt;
  const std::optional<Elimination> reason = elimination_from_name(*text);
  if (!reason) fail(path, "unknown elimination reason \"" + *text + "\" (docs/criteria.md)");
  return reason;
}

}  // namespace graspcell::records
