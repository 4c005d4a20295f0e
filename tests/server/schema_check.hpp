#pragma once
// A small validator for the JSON-schema subset the OpenAPI document uses: $ref (local),
// type (with OpenAPI 3.0's nullable), enum, required, properties, additionalProperties,
// items, minItems, maxItems, minimum, maximum, allOf.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace adit::test {

/// Every violation, as "path: problem"; empty when `value` conforms.
std::vector<std::string> validate(const nlohmann::json& value, const nlohmann::json& schema,
                                  const nlohmann::json& document, const std::string& path = "$");

/// The schema of `status`'s `media_type` body for `method` on the OpenAPI `route`
/// (e.g. "/v1/maps/{map}"), with response $refs resolved; null when not documented.
nlohmann::json response_schema(const nlohmann::json& document, const std::string& route,
                               const std::string& method, int status,
                               const std::string& media_type);

}  // namespace adit::test
