#pragma once
// Simulating one sensor frame: every ray cast at its own time from the pose at that
// time (so motion distorts the frame), against the rock, the infrastructure, the moving
// objects and the dust; range noise, dropouts and grazing losses from the sensor model.
//
// A frame's points are in the sensor frame *at each point's own time* (like a driver's
// raw output): deskew with the per-point time and the trajectory.

#include <cstdint>
#include <vector>

#include "adit/cloud.hpp"
#include "adit/sim/dynamics.hpp"
#include "adit/sim/raycaster.hpp"
#include "adit/sim/sensor.hpp"
#include "adit/sim/trajectory.hpp"

namespace adit::sim {

struct World {
  const TriangleMesh* mesh = nullptr;
  const RayCaster* caster = nullptr;
  std::vector<DustCloud> dust;
  std::vector<MovingObject> movers;
};

struct FrameEffects {
  bool noise = true;  ///< range noise and dropouts (off: exact ranges, for checks)
  bool dust = true;
  bool movers = true;
};

/// The frame starting at `frame_start_s`. PointCloud: origin zero, points in the sensor
/// frame at each point's time, time (absolute s), ring, intensity, classification.
PointCloud simulate_frame(const World& world, const SensorSpec& spec,
                          const SimTrajectory& trajectory, double frame_start_s,
                          const FrameEffects& effects, std::uint64_t seed);

/// Frame start times of `spec` over the trajectory (whole frames only).
std::vector<double> frame_times(const SensorSpec& spec, const SimTrajectory& trajectory);

}  // namespace adit::sim
