#pragma once
// JSON for a localization result (the body of POST /v1/maps/{map}/localize), in the
// frames and units of DESIGN.md: pose_map takes scan points into the map frame
// (matrix 4x4 row-major), pose_crs in the map's grid, covariance 6x6 in x, y, z, roll,
// pitch, yaw (m², rad²), times in milliseconds. Non-finite numbers become null.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string_view>

#include "adit/localize/result.hpp"

namespace adit::server {

/// "ambiguous", "degenerate", ...; null for Reason::none.
nlohmann::json reason_json(localize::Reason reason);

nlohmann::json pose_map_json(const Eigen::Isometry3d& T_map_scan);
nlohmann::json grid_pose_json(const localize::GridPose& pose);

/// Most poses trajectory_crs echoes (about 1.4 kB of JSON each): a longer trajectory is
/// echoed every k-th pose (trajectory_stride) and its last, so the answer stays ~3 MB.
inline constexpr std::size_t kMaxEchoedPoses = 2000;

/// The whole response. `extra_timing` (stage name -> ms, e.g. the server's queue wait
/// and decoding) is added to timing_ms and to its total.
nlohmann::json result_json(const localize::LocalizationResult& result, bool with_trajectory,
                           const std::vector<localize::StageTime>& extra_timing = {});

}  // namespace adit::server
