#include "adit/io/write.hpp"

#include "adit/io/atomic_write.hpp"

#include "formats.hpp"

namespace adit::io {

void write_cloud(const std::filesystem::path& path, const PointCloud& cloud, Format format,
                 const WriteOptions& options) {
  check_consistent(cloud);
  if (format == Format::laz || format == Format::e57)
    throw WriteError(path.string() + ": writing " + std::string(format_name(format)) +
                     " is not supported; write LAS, PLY, PCD or XYZ");
  write_atomically(path, [&](std::ostream& out) {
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
      default:
        detail::write_xyz(out, cloud);
        break;
    }
  });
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
