#pragma once
// Trajectory accuracy against ground truth: absolute trajectory error and relative
// translation error over path segments (KITTI style), with the estimate anchored at the
// ground truth's pose at the first estimated time (no least-squares alignment, so the
// figures include every bit of drift).

#include <vector>

#include "adit/trajectory.hpp"

namespace adit::slam {

struct SegmentError {
  double length_m = 0;       ///< requested segment length
  std::size_t segments = 0;  ///< segments evaluated (one per start pose)
  double mean_percent = 0;   ///< mean of |translation error| / length x 100
  double max_percent = 0;
};

struct TrajectoryErrors {
  double ate_rmse_m = 0;  ///< RMS position error
  double ate_max_m = 0;
  double final_error_m = 0;
  double length_m = 0;  ///< ground-truth path length over the estimate's span
  std::vector<SegmentError> segments;
};

/// Ground truth interpolated (linear, slerp) at `t`, clamped to its span.
Eigen::Isometry3d interpolate(const Trajectory& truth, double t);

/// Errors of `estimate` (poses in its own frame, first pose anywhere) against `truth` over
/// segments of `lengths` metres. Throws std::invalid_argument when either is empty.
TrajectoryErrors trajectory_errors(const Trajectory& estimate, const Trajectory& truth,
                                   const std::vector<double>& lengths);

}  // namespace adit::slam
