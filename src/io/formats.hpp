#pragma once
// The per-format readers and writers behind read_cloud / write_cloud.

#include <ostream>
#include <span>
#include <string>

#include "adit/io/read.hpp"
#include "adit/io/write.hpp"

namespace adit::io::detail {

ReadResult read_pcd(std::span<const std::byte> data, const std::string& name);
ReadResult read_ply(std::span<const std::byte> data, const std::string& name);
ReadResult read_las(std::span<const std::byte> data, const std::string& name);
ReadResult read_xyz(std::span<const std::byte> data, const std::string& name);

void write_pcd(std::ostream& out, const PointCloud& cloud, PcdEncoding encoding);
void write_ply(std::ostream& out, const PointCloud& cloud, PlyEncoding encoding,
               bool double_coordinates);
void write_las(std::ostream& out, const PointCloud& cloud, const WriteOptions& options);
void write_xyz(std::ostream& out, const PointCloud& cloud);

}  // namespace adit::io::detail
