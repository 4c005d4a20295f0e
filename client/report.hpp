#pragma once
// Human-readable text for the server's answers.

#include <nlohmann/json.hpp>
#include <ostream>

namespace adit::client {

/// The localize result: verdict, pose in grid and geographic coordinates, heading,
/// quality, ambiguity, the latest trajectory pose and timing.
void print_result(std::ostream& out, const nlohmann::json& result);

/// GET /v1/maps as a table.
void print_maps(std::ostream& out, const nlohmann::json& maps);

/// A problem+json error as one or two lines ("404 Not Found: no map named ...").
std::string describe_problem(int status, const std::string& body);

}  // namespace adit::client
