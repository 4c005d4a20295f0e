#pragma once
// The coordinates every reader accepts (clouds, trajectories): beyond them a file's numbers
// or its scale are wrong, and the engine's float32 offsets and voxel grids would fail later.

namespace adit::io {

/// Largest |coordinate| (m): every projected or geocentric CRS on Earth stays under 4e7.
inline constexpr double kMaxCoordinate = 1e8;
/// Farthest a point may lie from its cloud's origin (the first point, whole metres) along any
/// axis (m): float32 offsets keep 4 mm steps there; a mine map or a scan spans far less.
inline constexpr double kMaxReach = 5e4;

}  // namespace adit::io
