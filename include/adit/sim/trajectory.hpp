#pragma once
// Smooth sensor trajectories along floor paths: a walker (1-1.5 m/s, sway and bob, an
// optional look-around sweep) or a vehicle (3-8 m/s), sampled at a fixed rate and
// interpolated in between. Poses are T_world_sensor (sensor: x forward, y left, z up).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace adit::sim {

struct MotionConfig {
  double speed_mps = 1.2;       ///< cruise speed
  double accel_mps2 = 0.5;      ///< start/stop acceleration
  double height_m = 1.4;        ///< sensor above the floor centre
  double pitch_follow = 0.5;    ///< share of the path's slope the sensor pitches with
  double sway_m = 0.03;         ///< lateral sway amplitude (at half the step rate)
  double bob_m = 0.02;          ///< vertical bob amplitude (at the step rate)
  double step_hz = 1.8;         ///< steps per second (0 for a vehicle)
  double sway_yaw_deg = 2.0;    ///< yaw wobble amplitude
  double sway_roll_deg = 1.0;   ///< roll wobble amplitude
  double look_sweep_deg = 0.0;  ///< slow left-right look sweep amplitude (handheld flash)
  double look_sweep_hz = 0.12;
  double look_pitch_deg = 0.0;   ///< constant pitch up (+) of the sensor
  double turn_rate_dps = 40.0;   ///< in-place turns between legs
  double corner_radius_m = 1.5;  ///< corners of a leg are rounded over this distance
  double smoothing_s = 0.15;     ///< Gaussian smoothing of the sampled motion, 1 sigma
  double pause_s = 1.0;          ///< standing still at the start and the end
  double rate_hz = 200.0;        ///< sample rate (the IMU rate)
};

MotionConfig walking_motion();
MotionConfig vehicle_motion();

struct Pose {
  double t = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d isometry() const;
};

class SimTrajectory {
 public:
  SimTrajectory() = default;
  SimTrajectory(std::vector<Pose> samples, double rate_hz);
  double start() const { return samples_.front().t; }
  double end() const { return samples_.back().t; }
  double rate_hz() const { return rate_hz_; }
  const std::vector<Pose>& samples() const { return samples_; }
  bool empty() const { return samples_.empty(); }
  /// Interpolated pose (linear in position, slerp in rotation), clamped to [start, end].
  Pose at(double t) const;
  /// Distance travelled (sum of sample-to-sample steps).
  double length() const;

 private:
  std::vector<Pose> samples_;
  double rate_hz_ = 200.0;
};

/// A trajectory along `legs` (floor-centre polylines, each leg's end is the next one's
/// start; the sensor stops and turns in place between legs), starting at `start_time`.
/// Throws std::invalid_argument for empty or degenerate legs.
SimTrajectory make_trajectory(const std::vector<std::vector<Eigen::Vector3d>>& legs,
                              const MotionConfig& motion, double start_time, std::uint64_t seed);

}  // namespace adit::sim
