#pragma once
// Input of the front end: a folder of LiDAR frames with their timestamps, and an optional
// IMU CSV. This is the I/O side; the odometry itself sees only clouds and samples.
//
// Frames: every *.pcd, *.ply, *.las, *.xyz or KITTI *.bin (float32 x y z intensity) file
// of the folder, in file-name order. Timestamps, first found: `times.txt` (one number a
// line, KITTI style, one per frame), `timestamps.csv` (the last column of each line that
// parses as a number; a header line is skipped), else the file names (a stem that is a
// number is seconds, or nanoseconds when larger than 1e12). Per-point time, when the file
// has it, may be absolute or relative to the frame start; see Odometry.

#include <filesystem>
#include <string>
#include <vector>

#include "adit/cloud.hpp"
#include "adit/slam/imu.hpp"

namespace adit::slam {

struct FrameList {
  std::vector<std::filesystem::path> files;
  std::vector<double> times;  ///< s, one per file, strictly increasing
  std::string time_source;    ///< "times.txt", "timestamps.csv" or "file names"
};

/// Lists the frames of `dir`; throws std::runtime_error naming the problem (no frames, a
/// timestamp count that does not match, times not increasing, no timestamps at all).
FrameList list_frames(const std::filesystem::path& dir);

/// Reads one frame (adit::io::read_cloud, or a KITTI .bin). Throws adit::io::ReadError.
PointCloud read_frame(const std::filesystem::path& file);

/// Reads `t,gx,gy,gz,ax,ay,az` (s, rad/s, m/s^2 specific force, body frame); a header
/// line is skipped. Throws std::runtime_error naming the line for a malformed line or
/// times going backwards.
std::vector<ImuSample> read_imu_csv(const std::filesystem::path& file);

}  // namespace adit::slam
