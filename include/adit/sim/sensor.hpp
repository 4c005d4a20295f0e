#pragma once
// Sensor models: which rays a sensor fires in one frame, when, and what it returns.
// Sensor frame: x forward, y left, z up.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace adit::sim {

enum class SensorKind { spinning_multibeam, rotating_line, flash };

struct SensorSpec {
  std::string name;
  std::string description;
  SensorKind kind = SensorKind::spinning_multibeam;
  double frame_rate_hz = 10.0;  ///< frames written per second
  double min_range_m = 0.3;
  double max_range_m = 100.0;
  double range_sigma_m = 0.02;        ///< Gaussian range noise, 1 sigma
  double dropout_probability = 0.01;  ///< random missing returns
  double grazing_cos = 0.05;          ///< below this |cos(incidence)| a return is lost
  // spinning_multibeam: rings at elevations [lowest, highest], `azimuth_steps` per turn
  int beams = 16;
  double lowest_deg = -15.0, highest_deg = 15.0;
  int azimuth_steps = 1800;
  // rotating_line: a line of `line_points` over `line_fov_deg` in a plane through the
  // sensor x axis, `line_rate_hz` lines per second, the plane turning at `rotation_hz`.
  int line_points = 1080;
  double line_fov_deg = 270.0;
  double line_rate_hz = 40.0;
  double rotation_hz = 0.5;
  // flash: a pinhole grid of `columns` x `rows` over `hfov_deg` x `vfov_deg`.
  int columns = 256, rows = 192;
  double hfov_deg = 60.0, vfov_deg = 47.0;
};

/// The built-in sensors: "vlp16", "zeb_revo", "ipad".
const std::vector<SensorSpec>& sensors();
/// Throws std::invalid_argument naming the sensors when `name` is unknown.
const SensorSpec& sensor(const std::string& name);

struct SensorRay {
  Eigen::Vector3f direction;  ///< unit, sensor frame
  double time_offset_s;       ///< after the frame's start
  std::uint16_t ring;         ///< beam (multibeam), line index (line), row (flash)
};

/// The rays of the frame starting at absolute time `frame_start_s` (the rotating line's
/// head angle depends on absolute time), in firing order.
std::vector<SensorRay> frame_rays(const SensorSpec& spec, double frame_start_s);

/// Rays per second the sensor fires.
double rays_per_second(const SensorSpec& spec);

}  // namespace adit::sim
