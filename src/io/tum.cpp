#include "adit/io/tum.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "adit/io/atomic_write.hpp"
#include "adit/io/coordinate_limits.hpp"
#include "adit/io/mapped_file.hpp"
#include "adit/io/write.hpp"
#include "byte_reader.hpp"

namespace adit::io {
namespace {

bool next_number(std::string_view& s, double& v) {
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == ',')) ++i;
  s.remove_prefix(i);
  if (s.empty()) return false;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc()) return false;
  s.remove_prefix(static_cast<std::size_t>(p - s.data()));
  return s.empty() || s.front() == ' ' || s.front() == '\t' || s.front() == ',' ||
         s.front() == '\r';
}

}  // namespace

Trajectory parse_tum(std::string_view text, const std::string& name) {
  Trajectory traj;
  std::size_t line_no = 0;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;
    line.remove_prefix(first);
    double v[8];
    for (int k = 0; k < 8; ++k) {
      if (!next_number(line, v[k]) || !std::isfinite(v[k]))
        detail::fail(name, "line " + std::to_string(line_no) +
                               ": expected 8 finite numbers `t x y z qx qy qz qw`, value " +
                               std::to_string(k + 1) + " is missing or not a number");
    }
    for (int k = 1; k <= 3; ++k)
      if (std::abs(v[k]) > kMaxCoordinate)
        detail::fail(name, "line " + std::to_string(line_no) + ": position value " +
                               std::to_string(k) + " is beyond " +
                               std::to_string(static_cast<long long>(kMaxCoordinate)) +
                               " m, which no CRS on Earth reaches: not a trajectory in metres");
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    const double norm = q.norm();
    if (std::abs(norm - 1.0) > 1e-3)
      detail::fail(name, "line " + std::to_string(line_no) + ": quaternion norm " +
                             std::to_string(norm) + " is not 1 (order is qx qy qz qw)");
    if (!traj.poses.empty() && v[0] < traj.poses.back().t)
      detail::fail(name, "line " + std::to_string(line_no) + ": time " + std::to_string(v[0]) +
                             " goes backwards");
    TimedPose3 p;
    p.t = v[0];
    p.T = Eigen::Isometry3d::Identity();
    p.T.linear() = q.normalized().toRotationMatrix();
    p.T.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    traj.poses.push_back(p);
  }
  return traj;
}

Trajectory read_tum(const std::filesystem::path& path) {
  const MappedFile f(path);
  return parse_tum(detail::as_chars(f.bytes()), path.string());
}

void write_tum(std::ostream& out, const Trajectory& trajectory) {
  char buf[256];
  for (const auto& p : trajectory.poses) {
    const Eigen::Quaterniond q(p.T.linear());
    const Eigen::Vector3d t = p.T.translation();
    std::snprintf(buf, sizeof buf, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.t, t.x(), t.y(),
                  t.z(), q.x(), q.y(), q.z(), q.w());
    out << buf;
  }
}

void write_tum(const std::filesystem::path& path, const Trajectory& trajectory) {
  write_atomically(path, [&](std::ostream& out) { write_tum(out, trajectory); });
}

}  // namespace adit::io
