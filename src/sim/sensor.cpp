#include "adit/sim/sensor.hpp"

#include <cmath>
#include <stdexcept>

namespace adit::sim {
namespace {
constexpr double kDeg = M_PI / 180.0;

std::vector<SensorSpec> make_sensors() {
  SensorSpec v;
  v.name = "vlp16";
  v.description = "Velodyne VLP-16-like: 16 beams over +/-15 deg, 0.2 deg azimuth, 10 Hz, 100 m";
  v.kind = SensorKind::spinning_multibeam;
  v.frame_rate_hz = 10.0;
  v.max_range_m = 100.0;
  v.min_range_m = 0.5;
  v.range_sigma_m = 0.02;

  SensorSpec z;
  z.name = "zeb_revo";
  z.description =
      "GeoSLAM ZEB-REVO-like handheld: 270 deg line (1080 pts, 40 lines/s) turning at 0.5 Hz, "
      "30 m, 43,200 pts/s";
  z.kind = SensorKind::rotating_line;
  z.frame_rate_hz = 2.0;
  z.max_range_m = 30.0;
  z.min_range_m = 0.3;
  z.range_sigma_m = 0.015;

  SensorSpec f;
  f.name = "ipad";
  f.description = "iPad Pro LiDAR-like flash depth: 256x192 at 60 Hz, 60x47 deg, 5 m";
  f.kind = SensorKind::flash;
  f.frame_rate_hz = 60.0;
  f.max_range_m = 5.0;
  f.min_range_m = 0.2;
  f.range_sigma_m = 0.01;
  f.dropout_probability = 0.02;
  return {v, z, f};
}
}  // namespace

const std::vector<SensorSpec>& sensors() {
  static const std::vector<SensorSpec> list = make_sensors();
  return list;
}

const SensorSpec& sensor(const std::string& name) {
  for (const auto& s : sensors())
    if (s.name == name) return s;
  std::string names;
  for (const auto& s : sensors()) names += (names.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("unknown sensor '" + name + "'; sensors: " + names);
}

double rays_per_second(const SensorSpec& s) {
  switch (s.kind) {
    case SensorKind::spinning_multibeam:
      return s.beams * s.azimuth_steps * s.frame_rate_hz;
    case SensorKind::rotating_line:
      return s.line_points * s.line_rate_hz;
    case SensorKind::flash:
      return double(s.columns) * s.rows * s.frame_rate_hz;
  }
  return 0;
}

std::vector<SensorRay> frame_rays(const SensorSpec& s, double frame_start_s) {
  std::vector<SensorRay> rays;
  const double period = 1.0 / s.frame_rate_hz;
  switch (s.kind) {
    case SensorKind::spinning_multibeam: {
      rays.reserve(static_cast<std::size_t>(s.beams) * s.azimuth_steps);
      const double step = period / s.azimuth_steps;
      for (int a = 0; a < s.azimuth_steps; ++a) {
        // Turning counter-clockwise seen from above, starting behind the sensor.
        const double az = M_PI + 2.0 * M_PI * a / s.azimuth_steps;
        for (int b = 0; b < s.beams; ++b) {
          const double el =
              (s.lowest_deg + (s.highest_deg - s.lowest_deg) * b / (s.beams - 1)) * kDeg;
          const Eigen::Vector3f d(float(std::cos(el) * std::cos(az)),
                                  float(std::cos(el) * std::sin(az)), float(std::sin(el)));
          rays.push_back(
              {d, a * step + b * (step / (2.0 * s.beams)), static_cast<std::uint16_t>(b)});
        }
      }
      break;
    }
    case SensorKind::rotating_line: {
      const int lines = static_cast<int>(std::lround(s.line_rate_hz * period));
      rays.reserve(static_cast<std::size_t>(lines) * s.line_points);
      const double line_period = 1.0 / s.line_rate_hz;
      for (int l = 0; l < lines; ++l) {
        for (int p = 0; p < s.line_points; ++p) {
          const double dt = l * line_period + line_period * p / s.line_points;
          const double head = 2.0 * M_PI * s.rotation_hz * (frame_start_s + dt);
          // In-plane angle from -fov/2 to +fov/2 about the forward axis x.
          const double alpha =
              (-0.5 * s.line_fov_deg + s.line_fov_deg * (p + 0.5) / s.line_points) * kDeg;
          const Eigen::Vector3d d(std::cos(alpha), std::sin(alpha) * std::cos(head),
                                  std::sin(alpha) * std::sin(head));
          rays.push_back({d.cast<float>(), dt, static_cast<std::uint16_t>(l)});
        }
      }
      break;
    }
    case SensorKind::flash: {
      rays.reserve(static_cast<std::size_t>(s.columns) * s.rows);
      const double fx = 0.5 * s.columns / std::tan(0.5 * s.hfov_deg * kDeg);
      const double fy = 0.5 * s.rows / std::tan(0.5 * s.vfov_deg * kDeg);
      for (int r = 0; r < s.rows; ++r)
        for (int c = 0; c < s.columns; ++c) {
          const double y = -((c + 0.5) - 0.5 * s.columns) / fx;
          const double z = -((r + 0.5) - 0.5 * s.rows) / fy;
          const Eigen::Vector3d d = Eigen::Vector3d(1.0, y, z).normalized();
          rays.push_back({d.cast<float>(), 0.0, static_cast<std::uint16_t>(r)});
        }
      break;
    }
  }
  return rays;
}

}  // namespace adit::sim
