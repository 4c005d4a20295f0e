// check_response OPENAPI_JSON ROUTE METHOD STATUS FILE...
//
// Validates each FILE, a JSON response body, against the schema the OpenAPI document gives
// for that route, method and status (application/json). Prints every violation as
// "FILE: path: problem"; exits 0 when all conform, 1 when any does not, 2 on a usage error
// or an unreadable file.

#include <cstdio>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "schema_check.hpp"

namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: check_response OPENAPI_JSON ROUTE METHOD STATUS FILE...\n");
    return 2;
  }
  try {
    const nlohmann::json doc = read_json(argv[1]);
    const nlohmann::json schema =
        adit::test::response_schema(doc, argv[2], argv[3], std::stoi(argv[4]), "application/json");
    if (schema.is_null()) {
      std::fprintf(stderr, "%s %s %s: no application/json response documented\n", argv[3], argv[2],
                   argv[4]);
      return 2;
    }
    int bad = 0;
    for (int i = 5; i < argc; ++i)
      for (const auto& e : adit::test::validate(read_json(argv[i]), schema, doc)) {
        std::printf("%s: %s\n", argv[i], e.c_str());
        ++bad;
      }
    return bad ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "check_response: %s\n", e.what());
    return 2;
  }
}
