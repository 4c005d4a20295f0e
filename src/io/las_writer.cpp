// LAS writer: LAS 1.2 (point formats 0-3) and LAS 1.4 (0-3, 6-8). Coordinates are
// quantized in double against an offset at the cloud's minimum rounded down to a whole
// metre, so the stored integers stay small; the CRS goes out as WKT or GeoTIFF keys.

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "formats.hpp"
#include "las_crs.hpp"
#include "las_layout.hpp"

namespace adit::io::detail {

namespace {

using namespace las;

template <class T>
void put(std::byte* p, T v) {
  std::byte tmp[sizeof(T)];
  std::memcpy(tmp, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(tmp, tmp + sizeof(T));
  std::memcpy(p, tmp, sizeof(T));
}

void put_string(std::byte* p, std::string_view s, std::size_t width) {
  std::memcpy(p, s.data(), std::min(s.size(), width));
}

[[noreturn]] void refuse(const std::string& what) {
  throw WriteError("LAS writer: " + what);
}

std::vector<std::byte> vlr(std::string_view user, std::uint16_t id, std::string_view description,
                           std::span<const std::byte> payload) {
  if (payload.size() > std::numeric_limits<std::uint16_t>::max())
    refuse("record '" + std::string(description) + "' of " + std::to_string(payload.size()) +
           " bytes does not fit a VLR (65535 bytes at most)");
  std::vector<std::byte> v(kVlrHeaderSize + payload.size());
  put_string(v.data() + 2, user, 16);
  put<std::uint16_t>(v.data() + 18, id);
  put<std::uint16_t>(v.data() + 20, static_cast<std::uint16_t>(payload.size()));
  put_string(v.data() + 22, description, 32);
  std::copy(payload.begin(), payload.end(), v.begin() + kVlrHeaderSize);
  return v;
}

struct Records {
  std::vector<std::byte> bytes;
  std::uint32_t count = 0;
};

Records crs_records(const CrsTag& crs, int minor, std::uint16_t& global_encoding) {
  Records out;
  auto append = [&out](const std::vector<std::byte>& v) {
    out.bytes.insert(out.bytes.end(), v.begin(), v.end());
    ++out.count;
  };
  const bool geotiff_code = crs.epsg > 0 && crs.epsg <= 65535;
  if (crs.epsg != 0 && !geotiff_code && crs.wkt.empty())
    refuse("EPSG code " + std::to_string(crs.epsg) +
           " does not fit a GeoTIFF key and the cloud has no WKT to write instead");
  // LAS 1.4 states the CRS as WKT; GeoTIFF keys only when nothing but the code is known.
  // LAS 1.2 knows GeoTIFF keys; a WKT record is added when the cloud carries one.
  const bool write_wkt = !crs.wkt.empty();
  const bool write_geotiff = geotiff_code && (minor < 4 || !write_wkt);
  if (write_geotiff) {
    const auto keys = geokey_directory(crs.epsg);
    std::vector<std::byte> payload(keys.size() * 2);
    for (std::size_t i = 0; i < keys.size(); ++i)
      put<std::uint16_t>(payload.data() + 2 * i, keys[i]);
    append(vlr(kProjectionUser, kGeoKeyDirectory, "GeoTIFF GeoKeyDirectoryTag", payload));
  }
  if (write_wkt) {
    std::vector<std::byte> payload(crs.wkt.size() + 1);  // NUL-terminated
    std::memcpy(payload.data(), crs.wkt.data(), crs.wkt.size());
    append(vlr(kProjectionUser, kOgcWkt, "OGC COORDINATE SYSTEM WKT", payload));
    if (minor >= 4) global_encoding |= kWktCrs;
  }
  return out;
}

void creation_date(std::uint16_t& day_of_year, std::uint16_t& year) {
  using namespace std::chrono;
  const auto today = floor<days>(system_clock::now());
  const year_month_day ymd(today);
  const auto jan1 = sys_days(ymd.year() / January / 1);
  day_of_year = static_cast<std::uint16_t>((today - jan1).count() + 1);
  year = static_cast<std::uint16_t>(static_cast<int>(ymd.year()));
}

}  // namespace

namespace {

// What the file will be: version, point format, scale, and the points' bounds and offset.
struct LasPlan {
  int minor = 2, format = 0;
  double scale = 0.001;
  PointLayout layout;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();

  std::int32_t quantize(double v, int k) const {
    return static_cast<std::int32_t>(std::llround((v - offset[k]) / scale));
  }
  double dequantize(std::int32_t q, int k) const { return q * scale + offset[k]; }
};

// The options and the cloud checked against what LAS can hold; bounds in double, the offset
// the minimum rounded down to a whole metre.
LasPlan plan_las(const PointCloud& cloud, const WriteOptions& options) {
  LasPlan plan;
  const int minor = plan.minor = options.las_minor_version;
  if (minor != 2 && minor != 4)
    refuse("las_minor_version must be 2 or 4, not " + std::to_string(minor));
  const int format = plan.format =
      options.las_point_format == -1 ? (minor == 2 ? 0 : 6) : options.las_point_format;
  const bool allowed = (format >= 0 && format <= 3) || (minor == 4 && format >= 6 && format <= 8);
  if (!allowed)
    refuse("point data record format " + std::to_string(format) + " cannot be written as LAS 1." +
           std::to_string(minor) + " (LAS 1.2: 0-3; LAS 1.4: 0-3 and 6-8)");
  const double scale = plan.scale = options.las_scale;
  if (!std::isfinite(scale) || scale <= 0.0)
    refuse("las_scale must be a positive number of metres, not " + std::to_string(scale));
  const std::size_t n = cloud.size();
  if (minor == 2 && n > std::numeric_limits<std::uint32_t>::max())
    refuse(std::to_string(n) + " points do not fit LAS 1.2's 32-bit count: write LAS 1.4");
  plan.layout = point_layout(format);

  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = cloud.absolute(i);
    if (!a.allFinite()) refuse("point " + std::to_string(i) + " has a non-finite coordinate");
    if (i == 0) plan.lo = plan.hi = a;
    plan.lo = plan.lo.cwiseMin(a);
    plan.hi = plan.hi.cwiseMax(a);
  }
  plan.offset = n == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(plan.lo.array().floor());
  const double limit = static_cast<double>(std::numeric_limits<std::int32_t>::max()) - 0.5;
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if ((plan.hi[k] - plan.offset[k]) / scale > limit)
      refuse(std::string(axis[k]) + " spans " + std::to_string(plan.hi[k] - plan.offset[k]) +
             " m from the offset " + std::to_string(plan.offset[k]) +
             ", which does not fit LAS's 32-bit integers at scale " + std::to_string(scale) +
             " m: use a coarser las_scale");
  if (cloud.has_classification() && !plan.layout.extended) {
    const auto big = std::find_if(cloud.classification.begin(), cloud.classification.end(),
                                  [](std::uint8_t c) { return c > 31; });
    if (big != cloud.classification.end())
      refuse("classification " + std::to_string(*big) +
             " does not fit the 5 bits of point format " + std::to_string(format) +
             ": write LAS 1.4 with point format 6");
  }
  return plan;
}

std::vector<std::byte> las_header(const LasPlan& plan, std::size_t n, const Records& vlrs,
                                  std::uint16_t global_encoding) {
  const std::size_t header_size = min_header_size(plan.minor);
  std::vector<std::byte> h(header_size);
  put_string(h.data(), kSignature, 4);
  put<std::uint16_t>(&h[hdr::global_encoding], global_encoding);
  h[hdr::version_major] = std::byte{1};
  h[hdr::version_minor] = static_cast<std::byte>(plan.minor);
  put_string(&h[hdr::system_identifier], "Adit", 32);
  put_string(&h[hdr::generating_software], "Adit point cloud I/O", 32);
  std::uint16_t day = 0, year = 0;
  creation_date(day, year);
  put<std::uint16_t>(&h[hdr::creation_day], day);
  put<std::uint16_t>(&h[hdr::creation_year], year);
  put<std::uint16_t>(&h[hdr::header_size], static_cast<std::uint16_t>(header_size));
  put<std::uint32_t>(&h[hdr::offset_to_points],
                     static_cast<std::uint32_t>(header_size + vlrs.bytes.size()));
  put<std::uint32_t>(&h[hdr::number_of_vlrs], vlrs.count);
  h[hdr::point_format] = static_cast<std::byte>(plan.format);
  put<std::uint16_t>(&h[hdr::record_length], static_cast<std::uint16_t>(plan.layout.min_length));
  // Every point is written as return 1 of 1. LAS 1.4 point formats 6+ leave the legacy
  // counts at zero; older formats fill them when the count fits.
  const bool legacy = !plan.layout.extended && n <= std::numeric_limits<std::uint32_t>::max();
  if (legacy) {
    put<std::uint32_t>(&h[hdr::legacy_point_count], static_cast<std::uint32_t>(n));
    put<std::uint32_t>(&h[hdr::legacy_points_by_return], static_cast<std::uint32_t>(n));
  }
  for (int k = 0; k < 3; ++k) {
    put<double>(&h[hdr::scale + 8 * k], plan.scale);
    put<double>(&h[hdr::offset + 8 * k], plan.offset[k]);
    const double qlo = n == 0 ? 0.0 : plan.dequantize(plan.quantize(plan.lo[k], k), k);
    const double qhi = n == 0 ? 0.0 : plan.dequantize(plan.quantize(plan.hi[k], k), k);
    put<double>(&h[hdr::max_x + 16 * k], qhi);
    put<double>(&h[hdr::max_x + 16 * k + 8], qlo);
  }
  if (plan.minor >= 4) {
    put<std::uint64_t>(&h[hdr::point_count], n);
    put<std::uint64_t>(&h[hdr::points_by_return], n);
  }
  return h;
}

// The point records, in chunks.
void put_points(std::ostream& out, const PointCloud& cloud, const LasPlan& plan) {
  const PointLayout& layout = plan.layout;
  const std::size_t n = cloud.size(), length = layout.min_length;
  constexpr std::size_t kChunk = 8192;
  std::vector<std::byte> buf;
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t count = std::min(kChunk, n - start);
    buf.assign(count * length, std::byte{0});
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t i = start + j;
      std::byte* p = buf.data() + j * length;
      const Eigen::Vector3d a = cloud.absolute(i);
      for (int k = 0; k < 3; ++k) put<std::int32_t>(p + 4 * k, plan.quantize(a[k], k));
      if (cloud.has_intensity()) {
        const float v = cloud.intensity[i];
        const float c = std::isfinite(v) ? std::clamp(std::round(v), 0.f, 65535.f) : 0.f;
        put<std::uint16_t>(p + kIntensity, static_cast<std::uint16_t>(c));
      }
      p[kReturnByte] = layout.extended ? std::byte{0x11} : std::byte{0x09};  // return 1 of 1
      const std::uint8_t cls = cloud.has_classification() ? cloud.classification[i] : 0;
      p[layout.extended ? kExtendedClassification : kLegacyClassification] = std::byte{cls};
      if (layout.gps_time >= 0 && cloud.has_time()) put<double>(p + layout.gps_time, cloud.time[i]);
    }
    out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  }
}

}  // namespace

void write_las(std::ostream& out, const PointCloud& cloud, const WriteOptions& options) {
  const LasPlan plan = plan_las(cloud, options);
  std::uint16_t global_encoding = 0;
  const Records vlrs = crs_records(cloud.crs, plan.minor, global_encoding);
  const std::vector<std::byte> h = las_header(plan, cloud.size(), vlrs, global_encoding);
  out.write(reinterpret_cast<const char*>(h.data()), static_cast<std::streamsize>(h.size()));
  out.write(reinterpret_cast<const char*>(vlrs.bytes.data()),
            static_cast<std::streamsize>(vlrs.bytes.size()));
  put_points(out, cloud, plan);
}

}  // namespace adit::io::detail
