#pragma once
// Writing point clouds. Absolute coordinates are formed in double (origin + offset)
// and written so that they survive: LAS as scaled integers with the offset in the
// header, PLY and PCD as float when the origin is zero and as double otherwise,
// XYZ as decimal text with millimetre-or-better digits.

#include <filesystem>
#include <stdexcept>

#include "adit/cloud.hpp"
#include "adit/io/format.hpp"

namespace adit::io {

class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PcdEncoding { ascii, binary, binary_compressed };
enum class PlyEncoding { ascii, binary_little_endian, binary_big_endian };

struct WriteOptions {
  PcdEncoding pcd = PcdEncoding::binary;
  PlyEncoding ply = PlyEncoding::binary_little_endian;
  bool ply_double = true;     ///< PLY coordinates as double (absolute) or float (offsets)
  int las_minor_version = 4;  ///< 2 or 4
  int las_point_format = -1;  ///< 0..10; -1 chooses 0 for LAS 1.2 and 6 for LAS 1.4
  double las_scale = 0.001;   ///< metres per LAS integer step
};

/// Writes `cloud` in `format` (pcd, ply, las or xyz); throws WriteError on failure.
void write_cloud(const std::filesystem::path& path, const PointCloud& cloud, Format format,
                 const WriteOptions& options = {});

/// Chooses the format from the file extension (.pcd .ply .las .xyz .csv .txt .pts).
void write_cloud(const std::filesystem::path& path, const PointCloud& cloud,
                 const WriteOptions& options = {});

}  // namespace adit::io
