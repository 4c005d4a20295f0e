#include "map_cloud.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

namespace adit::server {
namespace {

static_assert(sizeof(float) == 4 && sizeof(double) == 8);

template <class T>
void put(std::string& out, std::size_t at, T value) {
  std::memcpy(out.data() + at, &value, sizeof(T));  // the server runs on little-endian hosts
}

template <class T>
T get(std::string_view in, std::size_t at) {
  T value;
  std::memcpy(&value, in.data() + at, sizeof(T));
  return value;
}

std::uint32_t saturate(std::size_t n) {
  return static_cast<std::uint32_t>(
      std::min<std::size_t>(n, std::numeric_limits<std::uint32_t>::max()));
}

}  // namespace

std::size_t decimated_count(std::size_t total, std::size_t max_points) {
  return std::min(total, max_points);
}

std::string encode_cloud(const Eigen::Vector3d& origin, std::span<const Eigen::Vector3f> points,
                         std::size_t max_points) {
  if (max_points == 0) throw std::invalid_argument("max_points must be at least 1");
  const std::size_t total = points.size();
  const std::size_t count = decimated_count(total, max_points);
  std::string out(kCloudHeaderBytes + 12 * count, '\0');
  std::memcpy(out.data(), kCloudMagic.data(), kCloudMagic.size());
  put(out, 8, saturate(count));
  put(out, 12, saturate(total));
  for (int k = 0; k < 3; ++k) put(out, 16 + 8 * static_cast<std::size_t>(k), origin[k]);
  char* dst = out.data() + kCloudHeaderBytes;
  for (std::size_t i = 0; i < count; ++i) {
    // Evenly spaced picks: i * total / count, computed without overflow for any size.
    const std::size_t src =
        count == total ? i : static_cast<std::size_t>(static_cast<long double>(i) * total / count);
    const Eigen::Vector3f& p = points[src];
    const float xyz[3] = {p.x(), p.y(), p.z()};
    std::memcpy(dst + 12 * i, xyz, 12);
  }
  return out;
}

DecodedCloud decode_cloud(std::string_view bytes) {
  if (bytes.size() < kCloudHeaderBytes) {
    throw std::invalid_argument("cloud: " + std::to_string(bytes.size()) +
                                " bytes, shorter than the 40-byte header");
  }
  if (bytes.substr(0, kCloudMagic.size()) != kCloudMagic) {
    throw std::invalid_argument("cloud: bad magic (expected ADITPTS1)");
  }
  DecodedCloud c;
  const auto count = get<std::uint32_t>(bytes, 8);
  c.total = get<std::uint32_t>(bytes, 12);
  for (int k = 0; k < 3; ++k)
    c.origin[k] = get<double>(bytes, 16 + 8 * static_cast<std::size_t>(k));
  if (bytes.size() != kCloudHeaderBytes + 12 * static_cast<std::size_t>(count)) {
    throw std::invalid_argument("cloud: " + std::to_string(bytes.size()) + " bytes for " +
                                std::to_string(count) + " points (expected " +
                                std::to_string(kCloudHeaderBytes + 12 * std::size_t{count}) + ")");
  }
  c.points.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    float xyz[3];
    std::memcpy(xyz, bytes.data() + kCloudHeaderBytes + 12 * i, 12);
    c.points[i] = Eigen::Vector3f(xyz[0], xyz[1], xyz[2]);
  }
  return c;
}

}  // namespace adit::server
