#pragma once
// The OpenAPI 3.0 document served at /openapi.json: every route, its statuses and the
// schemas of its bodies. tests/server checks the server against it.

#include <nlohmann/json.hpp>

namespace adit::server {

const nlohmann::json& openapi_document();

}  // namespace adit::server
