#include "schema_check.hpp"

#include <cmath>

namespace adit::test {
namespace {

using nlohmann::json;

const json& resolve(const json& schema, const json& document) {
  const json* s = &schema;
  for (int depth = 0; s->is_object() && s->contains("$ref") && depth < 32; ++depth) {
    const std::string ref = (*s)["$ref"].get<std::string>();
    if (ref.rfind("#/", 0) != 0) throw std::runtime_error("non-local $ref " + ref);
    s = &document.at(json::json_pointer(ref.substr(1)));
  }
  return *s;
}

bool has_type(const json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "integer") {
    return v.is_number_integer() ||
           (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
  }
  if (type == "number") return v.is_number();
  return false;
}

}  // namespace

std::vector<std::string> validate(const json& value, const json& schema_in, const json& document,
                                  const std::string& path) {
  std::vector<std::string> errors;
  const json& schema = resolve(schema_in, document);
  if (!schema.is_object()) return errors;
  const auto add = [&](const std::vector<std::string>& more) {
    errors.insert(errors.end(), more.begin(), more.end());
  };
  if (value.is_null() && schema.value("nullable", false)) return errors;
  if (schema.contains("allOf")) {
    for (const auto& sub : schema["allOf"]) add(validate(value, sub, document, path));
  }
  if (schema.contains("type")) {
    const std::string type = schema["type"].get<std::string>();
    if (!has_type(value, type)) {
      errors.push_back(path + ": expected " + type + ", got " + value.type_name());
      return errors;
    }
  }
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& e : schema["enum"]) found = found || e == value;
    if (!found)
      errors.push_back(path + ": " + value.dump() + " is not in " + schema["enum"].dump());
  }
  if (value.is_number()) {
    const double v = value.get<double>();
    if (schema.contains("minimum") && v < schema["minimum"].get<double>()) {
      errors.push_back(path + ": " + value.dump() + " < minimum");
    }
    if (schema.contains("maximum") && v > schema["maximum"].get<double>()) {
      errors.push_back(path + ": " + value.dump() + " > maximum");
    }
  }
  if (value.is_object()) {
    if (schema.contains("required")) {
      for (const auto& key : schema["required"]) {
        if (!value.contains(key.get<std::string>())) {
          errors.push_back(path + ": missing required '" + key.get<std::string>() + "'");
        }
      }
    }
    const json props = schema.value("properties", json::object());
    for (const auto& [key, v] : value.items()) {
      if (props.contains(key)) {
        add(validate(v, props[key], document, path + "." + key));
      } else if (schema.contains("additionalProperties")) {
        const json& ap = schema["additionalProperties"];
        if (ap.is_boolean() && !ap.get<bool>()) {
          errors.push_back(path + ": unexpected property '" + key + "'");
        } else if (ap.is_object()) {
          add(validate(v, ap, document, path + "." + key));
        }
      }
    }
  }
  if (value.is_array()) {
    if (schema.contains("minItems") && value.size() < schema["minItems"].get<std::size_t>()) {
      errors.push_back(path + ": fewer than minItems");
    }
    if (schema.contains("maxItems") && value.size() > schema["maxItems"].get<std::size_t>()) {
      errors.push_back(path + ": more than maxItems");
    }
    if (schema.contains("items")) {
      for (std::size_t i = 0; i < value.size(); ++i) {
        add(validate(value[i], schema["items"], document, path + "[" + std::to_string(i) + "]"));
      }
    }
  }
  return errors;
}

json response_schema(const json& document, const std::string& route, const std::string& method,
                     int status, const std::string& media_type_in) {
  // Parameters (charset, version) do not select the schema: "text/plain; version=0.0.4".
  std::string media_type = media_type_in.substr(0, media_type_in.find(';'));
  while (!media_type.empty() && media_type.back() == ' ') media_type.pop_back();
  const json& paths = document.at("paths");
  if (!paths.contains(route) || !paths[route].contains(method)) return nullptr;
  const json& responses = paths[route][method].at("responses");
  const std::string code = std::to_string(status);
  if (!responses.contains(code)) return nullptr;
  const json& response = resolve(responses[code], document);
  if (!response.contains("content") || !response["content"].contains(media_type)) return nullptr;
  return response["content"][media_type].value("schema", json::object());
}

}  // namespace adit::test
