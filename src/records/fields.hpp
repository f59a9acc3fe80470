#pragma once
/// Typed field access for the records' readers (internal to graspcell_records):
/// every failure is an InputError naming the source's file and line and the
/// field's dotted path.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "records/results.hpp"

namespace graspcell::records {

/// `v` as JSON, null when nullopt.
template <typename T>
nlohmann::json or_null(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

/// A reason's name (LiftFailure, Elimination), null when nullopt.
template <typename Reason>
nlohmann::json name_or_null(const std::optional<Reason>& v) {
  return v ? nlohmann::json(name(*v)) : nlohmann::json(nullptr);
}

class Fields {
 public:
  explicit Fields(const RecordSource& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const;
  /// The field, or nullptr if `object` has none of that name.
  const nlohmann::json* find(const nlohmann::json& object, const std::string& key) const;
  const nlohmann::json& get(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  std::string string(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  /// A string or an integer id, as text.
  std::string id(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  /// A boolean; `dflt` when absent (required if nullopt).
  bool boolean(const nlohmann::json& object, const std::string& key, const std::string& path,
               std::optional<bool> dflt) const;
  /// A number; `dflt` when absent (required if nullopt); null (a non-finite
  /// value as written) reads as `null_value`.
  double number(const nlohmann::json& object, const std::string& key, const std::string& path,
                std::optional<double> dflt, double null_value = 0.0) const;
  /// An integer; `dflt` when absent (required if nullopt).
  long long integer(const nlohmann::json& object, const std::string& key, const std::string& path,
                    std::optional<long long> dflt) const;
  /// A number, or nullopt when null or absent.
  std::optional<double> optional_number(const nlohmann::json& object, const std::string& key,
                                        const std::string& path) const;
  /// An integer, or nullopt when null or absent.
  std::optional<long long> optional_integer(const nlohmann::json& object, const std::string& key,
                                            const std::string& path) const;
  /// A list of strings; required.
  std::vector<std::string> strings(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  /// An object of numbers (e.g. stage -> ms), `path` naming it.
  std::map<std::string, double> numbers(const nlohmann::json& object, const std::string& path) const;
  /// A string, or nullopt when null or absent.
  std::optional<std::string> optional_string(const nlohmann::json& object, const std::string& key,
                                             const std::string& path) const;
  /// A lift failure's name (docs/physics.md), or nullopt when null or absent; an unknown name fails.
  std::optional<LiftFailure> lift_failure(const nlohmann::json& object, const std::string& key,
                                          const std::string& path) const;
  /// An elimination reason's name (docs/criteria.md), or nullopt when null or absent; an unknown name fails.
  std::optional<Elimination> elimination(const nlohmann::json& object, const std::string& key,
                                         const std::string& path) const;

 private:
  const RecordSource& source_;
};

}  // namespace graspcell::records
