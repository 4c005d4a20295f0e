#include "adit/io/read.hpp"

#include "adit/io/mapped_file.hpp"
#include "byte_reader.hpp"
#include "formats.hpp"

namespace adit::io {

ReadResult read_cloud(std::span<const std::byte> data, const std::string& name,
                      std::optional<Format> format) {
  if (data.empty()) detail::fail(name, "file is empty (0 bytes)");
  if (!format) format = detect_format(data.first(std::min<std::size_t>(data.size(), 4096)));
  if (!format)
    detail::fail(name,
                 "unrecognised format: not PCD, PLY, LAS or text XYZ/CSV (first bytes are "
                 "binary); give the format explicitly if the file is one of these");
  switch (*format) {
    case Format::pcd:
      return detail::read_pcd(data, name);
    case Format::ply:
      return detail::read_ply(data, name);
    case Format::las:
      return detail::read_las(data, name);
    case Format::xyz:
      return detail::read_xyz(data, name);
    case Format::laz:
      throw UnsupportedFormat(name +
                              ": LAZ (compressed LAS) cannot be read here: no LAZ library is "
                              "available. Decompress it to LAS first (e.g. `laszip -i in.laz "
                              "-o out.las` or PDAL `pdal translate in.laz out.las`)");
    case Format::e57:
      throw UnsupportedFormat(name +
                              ": E57 cannot be read here: no E57 library is available. Export "
                              "it to LAS, PLY or PCD first (e.g. with CloudCompare or PDAL)");
  }
  detail::fail(name, "unknown format");
}

ReadResult read_cloud(const std::filesystem::path& path, std::optional<Format> format) {
  const MappedFile file(path);
  return read_cloud(file.bytes(), path.string(), format);
}

}  // namespace adit::io
