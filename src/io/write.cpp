#include "adit/io/write.hpp"

#include <fstream>

#include "formats.hpp"

namespace adit::io {

void write_cloud(const std::filesystem::path& path, const PointCloud& cloud, Format format,
                 const WriteOptions& options) {
  check_consistent(cloud);
  // Write to a temporary name and rename, so a failed write never leaves half a file
  // under the requested name.
  std::filesystem::path tmp = path;
  tmp += ".part";
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw WriteError(path.string() + ": cannot open for writing");
    switch (format) {
      case Format::pcd:
        detail::write_pcd(out, cloud, options.pcd);
        break;
      case Format::ply:
        detail::write_ply(out, cloud, options.ply, options.ply_double);
        break;
      case Format::las:
        detail::write_las(out, cloud, options);
        break;
      case Format::xyz:
        detail::write_xyz(out, cloud);
        break;
      case Format::laz:
      case Format::e57:
        throw WriteError(path.string() + ": writing " + std::string(format_name(format)) +
                         " is not supported; write LAS, PLY, PCD or XYZ");
    }
    out.flush();
    if (!out) throw WriteError(path.string() + ": write failed (disk full?)");
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  std::filesystem::rename(tmp, path);
}

void write_cloud(const std::filesystem::path& path, const PointCloud& cloud,
                 const WriteOptions& options) {
  const auto f = parse_format(path.extension().string());
  if (!f)
    throw WriteError(path.string() +
                     ": cannot tell the format from the extension; use .las, .ply, .pcd or .xyz");
  write_cloud(path, cloud, *f, options);
}

}  // namespace adit::io
