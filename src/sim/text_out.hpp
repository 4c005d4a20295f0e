#pragma once
// Fixed-format text writers of the scenario (TUM trajectories, IMU and control-point CSV).

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "adit/fixed.hpp"
#include "adit/io/write.hpp"
#include "adit/sim/imu.hpp"
#include "adit/sim/trajectory.hpp"

namespace adit::sim::detail {

using adit::fixed;

inline std::ofstream open_text(const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw io::WriteError(path.string() + ": cannot open for writing");
  return out;
}

inline void close_text(std::ofstream& out, const std::filesystem::path& path) {
  out.flush();
  if (!out) throw io::WriteError(path.string() + ": write failed (disk full?)");
}

/// TUM lines "t x y z qx qy qz qw" for poses T(t) = transform * pose; quaternion w >= 0.
inline void write_tum(const std::filesystem::path& path, const std::vector<Pose>& poses,
                      int position_digits = 6) {
  std::ofstream out = open_text(path);
  out << "# t x y z qx qy qz qw\n";
  for (const Pose& p : poses) {
    Eigen::Quaterniond q = p.orientation.normalized();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    out << fixed(p.t, 6) << ' ' << fixed(p.position.x(), position_digits) << ' '
        << fixed(p.position.y(), position_digits) << ' ' << fixed(p.position.z(), position_digits)
        << ' ' << fixed(q.x(), 9) << ' ' << fixed(q.y(), 9) << ' ' << fixed(q.z(), 9) << ' '
        << fixed(q.w(), 9) << '\n';
  }
  close_text(out, path);
}

inline void write_imu(const std::filesystem::path& path, const ImuStream& imu) {
  std::ofstream out = open_text(path);
  out << "t,gx,gy,gz,ax,ay,az\n";
  for (const ImuSample& s : imu.samples)
    out << fixed(s.t, 6) << ',' << fixed(s.gyro.x(), 7) << ',' << fixed(s.gyro.y(), 7) << ','
        << fixed(s.gyro.z(), 7) << ',' << fixed(s.accel.x(), 6) << ',' << fixed(s.accel.y(), 6)
        << ',' << fixed(s.accel.z(), 6) << '\n';
  close_text(out, path);
}

}  // namespace adit::sim::detail
