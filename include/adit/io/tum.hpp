#pragma once
// TUM trajectory text: one pose a line, `t x y z qx qy qz qw`; '#' comments.

#include <filesystem>
#include <ostream>
#include <span>
#include <string>

#include "adit/trajectory.hpp"

namespace adit::io {

/// Parses TUM text; throws ReadError naming `name`, the line and the problem
/// (too few values, non-numbers, non-unit or zero quaternions, time going backwards).
Trajectory parse_tum(std::string_view text, const std::string& name);
Trajectory read_tum(const std::filesystem::path& path);

/// Writes with 9 decimals for time and 6 for metres (µm), 9 for quaternions.
void write_tum(std::ostream& out, const Trajectory& trajectory);
void write_tum(const std::filesystem::path& path, const Trajectory& trajectory);

}  // namespace adit::io
