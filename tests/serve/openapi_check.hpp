#pragma once
// The answers of graspcell serve checked against docs/openapi.yaml: the
// status must be documented for the route, and the body must fit the
// schema (type, nullable, enum, required, properties, items, min/maxItems,
// $ref), the subset of OpenAPI 3 the file uses.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

namespace graspcell::testing {

class OpenApi {
 public:
  explicit OpenApi(const std::filesystem::path& file) : root_(YAML::LoadFile(file.string())) {}

  /// What is wrong with answering `method route` with `status` and `body` ("" if nothing).
  std::string problems(const std::string& method, const std::string& route, int status,
                       const nlohmann::json& body) const {
    const YAML::Node operation = root_["paths"][route][method];
    if (!operation) return method + " " + route + " is not documented";
    YAML::Node response = operation["responses"][std::to_string(status)];
    if (!response) return "status " + std::to_string(status) + " of " + method + " " + route + " is not documented";
    response = resolve(response);
    std::vector<std::string> found;
    check(resolve(response["content"]["application/json"]["schema"]), body, "body", found);
    std::string all;
    for (const std::string& f : found) all += f + "\n";
    return all;
  }

 private:
  /// A node, or the node its $ref names ("#/components/KIND/NAME").
  YAML::Node resolve(const YAML::Node& node) const {
    if (!node["$ref"]) return node;
    const std::string ref = node["$ref"].as<std::string>();
    const std::string prefix = "#/components/";
    const std::size_t slash = ref.find('/', prefix.size());
    return resolve(root_["components"][ref.substr(prefix.size(), slash - prefix.size())][ref.substr(slash + 1)]);
  }

  static bool has_type(const std::string& type, const nlohmann::json& v) {
    if (type == "object") return v.is_object();
    if (type == "array") return v.is_array();
    if (type == "string") return v.is_string();
    if (type == "integer") return v.is_number_integer();
    if (type == "number") return v.is_number();
    if (type == "boolean") return v.is_boolean();
    return false;
  }

  void check(const YAML::Node& schema, const nlohmann::json& v, const std::string& at,
             std::vector<std::string>& found) const {
    if (v.is_null()) {
      if (!(schema["nullable"] && schema["nullable"].as<bool>())) found.push_back(at + ": null, not nullable");
      return;
    }
    if (schema["type"] && !has_type(schema["type"].as<std::string>(), v)) {
      found.push_back(at + ": not of type " + schema["type"].as<std::string>() + ": " + v.dump());
      return;
    }
    if (schema["enum"]) {
      bool listed = false;
      for (const YAML::Node& e : schema["enum"]) listed = listed || (v.is_string() && e.as<std::string>() == v);
      if (!listed) found.push_back(at + ": " + v.dump() + " is not in its enum");
    }
    if (v.is_object()) {
      for (const YAML::Node& key : schema["required"])
        if (!v.contains(key.as<std::string>())) found.push_back(at + ": no required '" + key.as<std::string>() + "'");
      for (const auto& property : schema["properties"]) {
        const std::string name = property.first.as<std::string>();
        if (v.contains(name)) check(resolve(property.second), v.at(name), at + "." + name, found);
      }
    }
    if (v.is_array()) {
      if (schema["minItems"] && v.size() < schema["minItems"].as<std::size_t>()) found.push_back(at + ": too few items");
      if (schema["maxItems"] && v.size() > schema["maxItems"].as<std::size_t>()) found.push_back(at + ": too many items");
      if (schema["items"])
        for (std::size_t i = 0; i < v.size(); ++i)
          check(resolve(schema["items"]), v[i], at + "[" + std::to_string(i) + "]", found);
    }
  }

  YAML::Node root_;
};

}  // namespace graspcell::testing
