// LAS reader and writer: round trips of large grid coordinates at LAS 1.2 and 1.4 with
// the CRS, every point data record format 0-10 from hand-built bytes, CRS records in
// VLRs and EVLRs, LAZ refusal, and a table of hostile headers.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "adit/io/read.hpp"
#include "adit/io/write.hpp"

namespace fs = std::filesystem;
using namespace adit::io;

namespace {

const std::string kWkt5186 =
    R"(PROJCS["Korea 2000 / Central Belt 2010",GEOGCS["Korea 2000",DATUM["Geocentric_datum_of_Korea",)"
    R"(SPHEROID["GRS 1980",6378137,298.257222101,AUTHORITY["EPSG","7019"]],AUTHORITY["EPSG","6737"]],)"
    R"(PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433],AUTHORITY["EPSG","4737"]],)"
    R"(PROJECTION["Transverse_Mercator"],PARAMETER["latitude_of_origin",38],)"
    R"(PARAMETER["central_meridian",127],PARAMETER["scale_factor",1],)"
    R"(PARAMETER["false_easting",200000],PARAMETER["false_northing",600000],)"
    R"(UNIT["metre",1],AUTHORITY["EPSG","5186"]])";

// ---- hand-built LAS files -------------------------------------------------------------

template <class T>
void put(std::string& s, std::size_t at, T v) {
  static_assert(std::endian::native == std::endian::little);
  if (s.size() < at + sizeof(T)) s.resize(at + sizeof(T), '\0');
  std::memcpy(s.data() + at, &v, sizeof(T));
}

struct RawPoint {
  std::int32_t X = 0, Y = 0, Z = 0;
  std::uint16_t intensity = 0;
  std::uint8_t classification = 0;
  double time = 0;
};

struct Record {
  std::string user;
  std::uint16_t id = 0;
  std::string payload;
};

struct LasSpec {
  int minor = 4;
  int format = 6;
  std::size_t extra_bytes = 0;
  std::uint16_t global_encoding = 0;
  double scale[3] = {0.001, 0.001, 0.001};
  double offset[3] = {212000.0, 598000.0, -400.0};
  std::vector<RawPoint> points;
  std::vector<Record> vlrs, evlrs;
};

constexpr std::size_t kBaseLength[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
constexpr int kTimeOffset[11] = {-1, 20, -1, 20, 20, 20, 22, 22, 22, 22, 22};

std::string record_bytes(const Record& r, bool extended) {
  std::string s(extended ? 60 : 54, '\0');
  std::memcpy(s.data() + 2, r.user.data(), std::min<std::size_t>(r.user.size(), 16));
  put<std::uint16_t>(s, 18, r.id);
  if (extended)
    put<std::uint64_t>(s, 20, r.payload.size());
  else
    put<std::uint16_t>(s, 20, static_cast<std::uint16_t>(r.payload.size()));
  return s + r.payload;
}

std::string build_las(const LasSpec& spec) {
  const std::size_t header = spec.minor >= 4 ? 375 : spec.minor == 3 ? 235 : 227;
  const std::size_t length = kBaseLength[spec.format] + spec.extra_bytes;
  std::string s(header, '\0');
  std::memcpy(s.data(), "LASF", 4);
  put<std::uint16_t>(s, 6, spec.global_encoding);
  put<std::uint8_t>(s, 24, 1);
  put<std::uint8_t>(s, 25, static_cast<std::uint8_t>(spec.minor));
  put<std::uint16_t>(s, 94, static_cast<std::uint16_t>(header));
  std::string vlrs;
  for (const auto& r : spec.vlrs) vlrs += record_bytes(r, false);
  put<std::uint32_t>(s, 96, static_cast<std::uint32_t>(header + vlrs.size()));
  put<std::uint32_t>(s, 100, static_cast<std::uint32_t>(spec.vlrs.size()));
  put<std::uint8_t>(s, 104, static_cast<std::uint8_t>(spec.format));
  put<std::uint16_t>(s, 105, static_cast<std::uint16_t>(length));
  if (spec.format < 6) put<std::uint32_t>(s, 107, static_cast<std::uint32_t>(spec.points.size()));
  for (int k = 0; k < 3; ++k) {
    put<double>(s, 131 + 8 * k, spec.scale[k]);
    put<double>(s, 155 + 8 * k, spec.offset[k]);
  }
  if (spec.minor >= 4) put<std::uint64_t>(s, 247, spec.points.size());
  s += vlrs;
  const bool extended = spec.format >= 6;
  for (const auto& p : spec.points) {
    std::string r(length, '\xAB');  // RGB, wave packets and extra bytes hold garbage
    put<std::int32_t>(r, 0, p.X);
    put<std::int32_t>(r, 4, p.Y);
    put<std::int32_t>(r, 8, p.Z);
    put<std::uint16_t>(r, 12, p.intensity);
    if (extended) {
      put<std::uint8_t>(r, 14, 0x11);
      put<std::uint8_t>(r, 15, 0x0F);  // every classification flag set
      put<std::uint8_t>(r, 16, p.classification);
    } else {
      put<std::uint8_t>(r, 14, 0x09);
      // synthetic, key-point and withheld flags set above the 5-bit class
      put<std::uint8_t>(r, 15, static_cast<std::uint8_t>(0xE0 | (p.classification & 0x1F)));
    }
    if (kTimeOffset[spec.format] >= 0)
      put<double>(r, static_cast<std::size_t>(kTimeOffset[spec.format]), p.time);
    s += r;
  }
  if (!spec.evlrs.empty()) {
    put<std::uint64_t>(s, 235, s.size());
    put<std::uint32_t>(s, 243, static_cast<std::uint32_t>(spec.evlrs.size()));
    for (const auto& r : spec.evlrs) s += record_bytes(r, true);
  }
  return s;
}

// Signed coordinates tens of kilometres apart: as far as a reader takes them
// (coordinate_limits.hpp, kMaxReach).
std::vector<RawPoint> sample_points(bool extended) {
  return {{345678, 765432, 49750, 1000, static_cast<std::uint8_t>(extended ? 200 : 2), 1.5},
          {-1000, 0, 16000000, 65535, 6, 123456.25},
          {40000000, -40000000, 0, 0, 31, -7.0}};
}

ReadResult read_bytes(const std::string& s, const std::string& name,
                      std::optional<Format> f = Format::las) {
  return read_cloud(std::as_bytes(std::span(s.data(), s.size())), name, f);
}

// ---- files written by Adit ------------------------------------------------------------

adit::PointCloud grid_cloud(std::size_t n, std::uint32_t seed) {
  adit::PointCloud c;
  c.origin = {212345.0, 598765.0, -351.0};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-40.f, 40.f);
  c.points.emplace_back(0.678f, 0.432f, 0.75f);  // E 212345.678, N 598765.432, H -350.25
  for (std::size_t i = 1; i < n; ++i) c.points.emplace_back(u(rng), u(rng), u(rng) * 0.1f);
  for (std::size_t i = 0; i < n; ++i) {
    c.intensity.push_back(static_cast<float>((i * 37) % 70000));  // some above 65535
    c.time.push_back(1.0e9 + 0.001 * static_cast<double>(i));
    c.classification.push_back(static_cast<std::uint8_t>(i % 22));
  }
  c.crs.wkt = kWkt5186;
  c.crs.epsg = 5186;
  return c;
}

fs::path temp_file(const std::string& stem) {
  return fs::temp_directory_path() / ("adit_test_las_" + std::to_string(::getpid()) + "_" + stem);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class T>
T get(const std::string& s, std::size_t at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof(T));
  return v;
}

void expect_round_trip(int minor, int format) {
  SCOPED_TRACE("LAS 1." + std::to_string(minor) + " PDRF " + std::to_string(format));
  const auto cloud = grid_cloud(500, 11);
  WriteOptions o;
  o.las_minor_version = minor;
  o.las_point_format = format;
  const fs::path path = temp_file("rt.las");
  write_cloud(path, cloud, o);
  const ReadResult r = read_cloud(path);
  fs::remove(path);
  ASSERT_EQ(r.cloud.size(), cloud.size());
  EXPECT_EQ(r.format, Format::las);
  EXPECT_EQ(r.declared_points, cloud.size());
  double worst = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    worst = std::max(worst, (r.cloud.absolute(i) - cloud.absolute(i)).cwiseAbs().maxCoeff());
  EXPECT_LE(worst, 0.001);   // acceptance: 1 mm
  EXPECT_LE(worst, 0.0006);  // scale 0.001 rounds to 0.5 mm, plus float offsets
  const Eigen::Vector3d first = r.cloud.absolute(0);
  EXPECT_NEAR(first.x(), 212345.678, 0.001);
  EXPECT_NEAR(first.y(), 598765.432, 0.001);
  EXPECT_NEAR(first.z(), -350.25, 0.001);
  ASSERT_EQ(r.cloud.intensity.size(), cloud.size());
  ASSERT_EQ(r.cloud.classification.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(r.cloud.intensity[i], std::min(cloud.intensity[i], 65535.f));
    EXPECT_EQ(r.cloud.classification[i], cloud.classification[i]);
  }
  const bool has_time = format == 1 || format == 3 || format >= 6 || (format == -1 && minor == 4);
  ASSERT_EQ(r.cloud.has_time(), has_time);
  if (has_time) {
    for (std::size_t i = 0; i < cloud.size(); ++i) EXPECT_EQ(r.cloud.time[i], cloud.time[i]);
  }
  EXPECT_EQ(r.cloud.crs.epsg, 5186);
  EXPECT_EQ(r.cloud.crs.wkt, kWkt5186);
}

}  // namespace

TEST(Las, Las14RoundTripKeepsGridCoordinatesToAMillimetreAndTheCrs) {
  expect_round_trip(4, -1);
  expect_round_trip(4, 7);
  expect_round_trip(4, 8);
}

TEST(Las, Las12RoundTripKeepsGridCoordinatesToAMillimetreAndTheCrs) {
  expect_round_trip(2, -1);
  for (int f : {1, 2, 3}) expect_round_trip(2, f);
}

TEST(Las, WrittenHeaderHoldsOffsetBoundsAndCounts) {
  auto cloud = grid_cloud(300, 5);
  cloud.crs = {};
  for (int minor : {2, 4}) {
    SCOPED_TRACE(minor);
    WriteOptions o;
    o.las_minor_version = minor;
    const fs::path path = temp_file("hdr.las");
    write_cloud(path, cloud, o);
    const std::string s = slurp(path);
    fs::remove(path);
    const adit::Bounds b = adit::bounds(cloud);
    EXPECT_EQ(s.substr(0, 4), "LASF");
    EXPECT_EQ(get<std::uint8_t>(s, 25), minor);
    EXPECT_EQ(get<std::uint8_t>(s, 104), minor == 2 ? 0 : 6);
    EXPECT_EQ(get<std::uint16_t>(s, 105), minor == 2 ? 20 : 30);
    EXPECT_EQ(get<std::uint16_t>(s, 94), minor == 2 ? 227 : 375);
    EXPECT_EQ(get<std::uint32_t>(s, 100), 0u);  // no CRS, no VLR
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(get<double>(s, 131 + 8 * k), 0.001);
      EXPECT_EQ(get<double>(s, 155 + 8 * k), std::floor(b.min[k]));  // whole-metre offset
      EXPECT_NEAR(get<double>(s, 179 + 16 * k), b.max[k], 0.0005);
      EXPECT_NEAR(get<double>(s, 187 + 16 * k), b.min[k], 0.0005);
    }
    if (minor == 2) {
      EXPECT_EQ(get<std::uint32_t>(s, 107), 300u);
      EXPECT_EQ(get<std::uint32_t>(s, 111), 300u);  // all first returns
      EXPECT_EQ(s.size(), 227u + 300u * 20u);
    } else {
      EXPECT_EQ(get<std::uint32_t>(s, 107), 0u);  // legacy count is zero for PDRF 6
      EXPECT_EQ(get<std::uint64_t>(s, 247), 300u);
      EXPECT_EQ(get<std::uint64_t>(s, 255), 300u);
      EXPECT_EQ(get<std::uint16_t>(s, 6) & 0x10, 0);  // no WKT
      EXPECT_EQ(s.size(), 375u + 300u * 30u);
    }
  }
}

TEST(Las, WritesTheCrsAsWktIn14AndGeoTiffKeysIn12) {
  adit::PointCloud cloud = grid_cloud(10, 3);
  cloud.crs.wkt.clear();  // only the code is known
  for (int minor : {2, 4}) {
    SCOPED_TRACE(minor);
    WriteOptions o;
    o.las_minor_version = minor;
    const fs::path path = temp_file("crs.las");
    write_cloud(path, cloud, o);
    const ReadResult r = read_cloud(path);
    const std::string s = slurp(path);
    fs::remove(path);
    EXPECT_EQ(r.cloud.crs.epsg, 5186);
    EXPECT_TRUE(r.cloud.crs.wkt.empty());
    const std::size_t header = get<std::uint16_t>(s, 94);
    EXPECT_EQ(s.substr(header + 2, 15), "LASF_Projection");
    EXPECT_EQ(get<std::uint16_t>(s, header + 18), 34735);
  }
  cloud.crs = {kWkt5186, 5186};
  WriteOptions o;
  const fs::path path = temp_file("wkt.las");
  write_cloud(path, cloud, o);
  const std::string s = slurp(path);
  fs::remove(path);
  EXPECT_EQ(get<std::uint16_t>(s, 6) & 0x10, 0x10);  // WKT global encoding bit
  EXPECT_EQ(get<std::uint32_t>(s, 100), 1u);
  EXPECT_EQ(get<std::uint16_t>(s, 375 + 18), 2112);
  EXPECT_EQ(s.substr(375 + 54, kWkt5186.size()), kWkt5186);
}

TEST(Las, WriterRefusesWhatLasCannotHold) {
  adit::PointCloud far = grid_cloud(3, 1);
  far.points[1] = {3.0e6f, 0.f, 0.f};  // 3000 km at 1 mm does not fit int32
  auto write_error = [](const adit::PointCloud& c, const WriteOptions& o) {
    try {
      write_cloud(temp_file("bad.las"), c, Format::las, o);
    } catch (const WriteError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(write_error(far, {}).find("does not fit LAS's 32-bit integers"), std::string::npos);
  WriteOptions coarse;
  coarse.las_scale = 0.01;
  EXPECT_EQ(write_error(far, coarse), "no error");
  fs::remove(temp_file("bad.las"));
  WriteOptions o;
  o.las_minor_version = 3;
  EXPECT_NE(write_error(grid_cloud(3, 1), o).find("must be 2 or 4"), std::string::npos);
  o.las_minor_version = 2;
  o.las_point_format = 6;
  EXPECT_NE(write_error(grid_cloud(3, 1), o).find("cannot be written as LAS 1.2"),
            std::string::npos);
  o.las_point_format = 0;
  o.las_scale = 0.0;
  EXPECT_NE(write_error(grid_cloud(3, 1), o).find("las_scale"), std::string::npos);
  o.las_scale = 0.001;
  adit::PointCloud classes = grid_cloud(3, 1);
  classes.classification[2] = 64;
  EXPECT_NE(write_error(classes, o).find("does not fit the 5 bits"), std::string::npos);
  EXPECT_FALSE(fs::exists(temp_file("bad.las")));  // a failed write leaves no file
}

TEST(Las, ReadsEveryPointFormatFromHandBuiltBytes) {
  for (int minor : {2, 3, 4}) {
    for (int format = 0; format <= 10; ++format) {
      if (minor < 4 && format >= 6) continue;
      for (std::size_t extra : {std::size_t{0}, std::size_t{7}}) {
        SCOPED_TRACE("LAS 1." + std::to_string(minor) + " PDRF " + std::to_string(format) +
                     " extra " + std::to_string(extra));
        LasSpec spec;
        spec.minor = minor;
        spec.format = format;
        spec.extra_bytes = extra;
        spec.scale[2] = 0.0025;
        const bool extended = format >= 6;
        spec.points = sample_points(extended);
        const ReadResult r = read_bytes(build_las(spec), "pdrf.las");
        ASSERT_EQ(r.cloud.size(), 3u);
        EXPECT_EQ(r.declared_points, 3u);
        EXPECT_EQ(r.encoding, "LAS 1." + std::to_string(minor) + " PDRF " + std::to_string(format));
        const bool has_time = kTimeOffset[format] >= 0;
        ASSERT_EQ(r.cloud.has_time(), has_time);
        ASSERT_TRUE(r.cloud.has_intensity());
        ASSERT_TRUE(r.cloud.has_classification());
        EXPECT_EQ(std::count(r.fields.begin(), r.fields.end(), "gps_time"), has_time ? 1 : 0);
        EXPECT_EQ(r.fields.back().rfind("extra_bytes", 0) == 0, extra > 0);
        for (std::size_t i = 0; i < 3; ++i) {
          const RawPoint& p = spec.points[i];
          const Eigen::Vector3d want(p.X * 0.001 + 212000.0, p.Y * 0.001 + 598000.0,
                                     p.Z * 0.0025 - 400.0);
          const Eigen::Vector3d got = r.cloud.absolute(i);
          // float offsets from a whole-metre origin: relative 6e-8 of the spread
          const double tol = 1e-7 * std::max(1.0, (want - r.cloud.origin).cwiseAbs().maxCoeff());
          EXPECT_NEAR(got.x(), want.x(), tol);
          EXPECT_NEAR(got.y(), want.y(), tol);
          EXPECT_NEAR(got.z(), want.z(), tol);
          EXPECT_EQ(r.cloud.intensity[i], p.intensity);
          EXPECT_EQ(r.cloud.classification[i], extended ? p.classification : p.classification & 31);
          if (has_time) {
            EXPECT_EQ(r.cloud.time[i], p.time);
          }
        }
        // The first point's absolute coordinates survive exactly (origin in double).
        EXPECT_EQ(r.cloud.origin, Eigen::Vector3d(212345.0, 598765.0, -276.0));
        EXPECT_NEAR(r.cloud.points[0].x(), 0.678f, 1e-6);
      }
    }
  }
}

TEST(Las, ReadsWktFromAnEvlrAndGeoTiffKeysFromAVlr) {
  LasSpec spec;
  spec.points = sample_points(true);
  spec.global_encoding = 0x10;
  spec.evlrs.push_back({"LASF_Projection", 2112, kWkt5186 + std::string(1, '\0')});
  spec.evlrs.push_back({"someone_else", 7, std::string(100, 'x')});
  ReadResult r = read_bytes(build_las(spec), "evlr.las");
  EXPECT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.cloud.crs.wkt, kWkt5186);
  EXPECT_EQ(r.cloud.crs.epsg, 5186);  // the WKT's last AUTHORITY, not the datum's 6737

  auto geokeys = [](std::vector<std::uint16_t> keys) {
    std::string s;
    for (auto k : keys) s.append(reinterpret_cast<const char*>(&k), 2);
    return s;
  };
  LasSpec v12;
  v12.minor = 2;
  v12.format = 1;
  v12.points = sample_points(false);
  v12.vlrs.push_back({"LASF_Projection", 34735,
                      geokeys({1, 1, 0, 3, 1024, 0, 1, 1, 3072, 0, 1, 32652, 3076, 0, 1, 9001})});
  r = read_bytes(build_las(v12), "geotiff.las");
  EXPECT_EQ(r.cloud.crs.epsg, 32652);
  EXPECT_TRUE(r.cloud.crs.wkt.empty());
  v12.vlrs[0].payload = geokeys({1, 1, 0, 2, 1024, 0, 1, 2, 2048, 0, 1, 4326});
  EXPECT_EQ(read_bytes(build_las(v12), "geographic.las").cloud.crs.epsg, 4326);
  v12.vlrs[0].payload = geokeys({1, 1, 0, 40, 1024, 0, 1, 2});  // 40 keys stated, 1 present
  try {
    read_bytes(build_las(v12), "badkeys.las");
    ADD_FAILURE() << "accepted a GeoKeyDirectory with a lying key count";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("badkeys.las: LAS GeoKeyDirectory states 40 keys"),
              std::string::npos)
        << e.what();
  }
}

TEST(Las, CoordinatesThousandsOfKilometresApartAreRefusedByPoint) {
  LasSpec spec;  // int32 extremes at a 1 mm scale: 2147 km from the first point
  spec.points = sample_points(false);
  spec.points[1].Z = 2147483647;
  try {
    read_bytes(build_las(spec), "far.las");
    ADD_FAILURE() << "a point 2147 km from the first was read";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("far.las: point 1 at"), std::string::npos) << e.what();
  }
}

TEST(Las, RefusesLazSayingToDecompress) {
  LasSpec spec;
  spec.points = sample_points(true);
  std::string laz = build_las(spec);
  laz[104] = static_cast<char>(6 | 0x80);
  for (auto f : {std::optional<Format>{}, std::optional<Format>{Format::las}}) {
    try {
      read_bytes(laz, "scan.laz", f);
      ADD_FAILURE() << "LAZ accepted";
    } catch (const UnsupportedFormat& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("scan.laz: ", 0), 0u) << what;
      EXPECT_NE(what.find("LAZ"), std::string::npos) << what;
      EXPECT_NE(what.find("ecompress it to LAS"), std::string::npos) << what;
    }
  }
  spec.vlrs.push_back({"laszip encoded", 22204, std::string(34, '\0')});
  try {
    read_bytes(build_las(spec), "vlr.laz");
    ADD_FAILURE() << "LAZ with a LASzip VLR accepted";
  } catch (const UnsupportedFormat& e) {
    EXPECT_NE(std::string(e.what()).find("LASzip VLR"), std::string::npos) << e.what();
  }
}

TEST(Las, ZeroPointsReadAsAnEmptyCloud) {
  LasSpec spec;
  const ReadResult r = read_bytes(build_las(spec), "empty.las");
  EXPECT_TRUE(r.cloud.empty());
  EXPECT_EQ(r.declared_points, 0u);
  EXPECT_EQ(r.dropped_nonfinite, 0u);
  for (int minor : {2, 4}) {  // and Adit writes an empty cloud that reads back empty
    WriteOptions o;
    o.las_minor_version = minor;
    const fs::path path = temp_file("empty.las");
    write_cloud(path, adit::PointCloud{}, o);
    EXPECT_EQ(fs::file_size(path), minor == 2 ? 227u : 375u);
    EXPECT_TRUE(read_cloud(path).cloud.empty());
    fs::remove(path);
  }
}

TEST(Las, DispatchDetectsLasAndACallersFormatOverrides) {
  LasSpec spec;
  spec.points = sample_points(true);
  const std::string las = build_las(spec);
  EXPECT_EQ(read_bytes(las, "a.las", std::nullopt).format, Format::las);
  EXPECT_EQ(detect_format(std::as_bytes(std::span(las.data(), las.size()))), Format::las);
  try {
    read_bytes(las, "a.las", Format::xyz);
    ADD_FAILURE() << "LAS bytes read as XYZ";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("a.las: not a text XYZ"), std::string::npos) << e.what();
  }
  try {
    read_bytes("1 2 3\n4 5 6\n", "b.xyz", Format::las);
    ADD_FAILURE() << "text read as LAS";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("b.xyz: not a LAS file"), std::string::npos) << e.what();
  }
}

// ---- hostile headers ------------------------------------------------------------------

namespace {

struct Hostile {
  const char* what;
  std::function<void(std::string&)> damage;
  const char* message;  // substring of the ReadError
};

std::string small_valid_las(int minor = 4, int format = 6) {
  LasSpec spec;
  spec.minor = minor;
  spec.format = format;
  spec.points = sample_points(format >= 6);
  spec.vlrs.push_back({"LASF_Projection", 2112, kWkt5186 + std::string(1, '\0')});
  return build_las(spec);
}

}  // namespace

TEST(LasHostile, TableOfLyingHeadersIsRefusedNamingTheProblem) {
  const std::size_t vlr = 375;                                // first VLR
  const std::size_t points = vlr + 54 + kWkt5186.size() + 1;  // offset to point data
  const std::vector<Hostile> table = {
      {"wrong magic", [](std::string& s) { s[0] = 'X'; }, "signature is not 'LASF'"},
      {"version 2.0", [](std::string& s) { s[24] = 2; }, "LAS version 2.4 is not supported"},
      {"version 1.5", [](std::string& s) { s[25] = 5; }, "LAS version 1.5 is not supported"},
      {"header size below 1.4's 375", [](std::string& s) { put<std::uint16_t>(s, 94, 227); },
       "smaller than the version's minimum"},
      {"header size past the end", [](std::string& s) { put<std::uint16_t>(s, 94, 65000); },
       "longer than the file"},
      {"point offset inside the header", [](std::string& s) { put<std::uint32_t>(s, 96, 100); },
       "lies inside the 375-byte header"},
      {"point offset past the end", [](std::string& s) { put<std::uint32_t>(s, 96, 1u << 30); },
       "lies past the end"},
      {"unknown point format 11", [](std::string& s) { s[104] = 11; },
       "unknown LAS point data record format 11"},
      {"record shorter than the format", [](std::string& s) { put<std::uint16_t>(s, 105, 29); },
       "record length 29 is shorter than the 30 bytes"},
      {"count one too many", [](std::string& s) { put<std::uint64_t>(s, 247, 4); },
       "states 4 points of 30 bytes but only 90 bytes"},
      {"count one too few", [](std::string& s) { put<std::uint64_t>(s, 247, 2); },
       "no EVLR explains the rest: the point count is wrong"},
      {"10^12 points", [](std::string& s) { put<std::uint64_t>(s, 247, 1000000000000ull); },
       "states 1000000000000 points"},
      {"legacy count disagrees", [](std::string& s) { put<std::uint32_t>(s, 107, 5); },
       "legacy point count 5 disagrees with the 64-bit point count 3"},
      {"zero X scale", [](std::string& s) { put<double>(s, 131, 0.0); }, "X scale factor is 0"},
      {"zero Z scale", [](std::string& s) { put<double>(s, 147, 0.0); }, "Z scale factor is 0"},
      {"NaN Y scale", [](std::string& s) { put<double>(s, 139, std::nan("")); },
       "Y scale factor is nan"},
      {"infinite offset",
       [](std::string& s) { put<double>(s, 163, std::numeric_limits<double>::infinity()); },
       "Y offset is not finite"},
      {"VLR count beyond the room", [](std::string& s) { put<std::uint32_t>(s, 100, 1000); },
       "states 1000 VLRs but there is room for at most"},
      {"VLR length past the point data",
       [vlr](std::string& s) { put<std::uint16_t>(s, vlr + 20, 60000); },
       "runs past the start of the point data"},
      {"first EVLR past the end",
       [](std::string& s) {
         put<std::uint64_t>(s, 235, s.size() + 100);
         put<std::uint32_t>(s, 243, 1);
       },
       "lies outside the file's point data and end"},
      {"EVLRs stated but file ends",
       [](std::string& s) {
         put<std::uint64_t>(s, 235, s.size());
         put<std::uint32_t>(s, 243, 2);
       },
       "states 2 EVLRs but the file has room for at most 0"},
      {"EVLR length past the end",
       [](std::string& s) {
         put<std::uint64_t>(s, 235, s.size());
         put<std::uint32_t>(s, 243, 1);
         std::string e(60, '\0');
         put<std::uint64_t>(e, 20, 1ull << 40);
         s += e;
       },
       "runs past the end of the file"},
      {"first EVLR inside the points",
       [points](std::string& s) {
         put<std::uint64_t>(s, 235, points + 30);
         put<std::uint32_t>(s, 243, 1);
         s += std::string(60, '\0');
       },
       "but only 30 bytes of point data are present"},
  };
  const std::string valid = small_valid_las();
  ASSERT_EQ(read_bytes(valid, "valid.las").cloud.size(), 3u);
  ASSERT_EQ(get<std::uint32_t>(valid, 96), points);
  for (const auto& h : table) {
    SCOPED_TRACE(h.what);
    std::string s = valid;
    h.damage(s);
    try {
      read_bytes(s, "hostile.las");
      ADD_FAILURE() << "accepted";
    } catch (const ReadError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("hostile.las: ", 0), 0u) << what;
      EXPECT_NE(what.find(h.message), std::string::npos) << what;
    }
  }
}

TEST(LasHostile, Las12LegacyCountLiesAreRefused) {
  const std::string valid = small_valid_las(2, 3);
  ASSERT_EQ(read_bytes(valid, "v12.las").cloud.size(), 3u);
  for (std::uint32_t count : {0u, 2u, 4u, 4000000000u}) {
    SCOPED_TRACE(count);
    std::string s = valid;
    put<std::uint32_t>(s, 107, count);
    EXPECT_THROW(read_bytes(s, "v12.las"), ReadError);
  }
}

TEST(LasHostile, EveryTruncationOfASmallFileIsRefused) {
  for (int minor : {2, 4}) {
    const std::string valid = small_valid_las(minor, minor == 2 ? 1 : 7);
    for (std::size_t cut = 0; cut < valid.size(); ++cut) {
      const std::string s = valid.substr(0, cut);
      try {
        read_bytes(s, "cut.las");
        ADD_FAILURE() << "accepted a file cut at " << cut << " of " << valid.size();
      } catch (const ReadError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("cut.las: ", 0), 0u) << e.what();
      }
    }
  }
}

TEST(LasHostile, RandomBytesAndBitFlipsNeverCrash) {
  std::mt19937_64 rng(20261214);
  const std::string valid = small_valid_las();
  int refused = 0, read = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string s;
    if (trial % 3 == 0) {  // random bytes behind a LAS signature
      s.assign(4 + rng() % 1024, '\0');
      for (auto& c : s) c = static_cast<char>(rng());
      std::memcpy(s.data(), "LASF", 4);
    } else {  // a few flipped bits in a valid file
      s = valid;
      for (int k = 0; k < 1 + trial % 5; ++k)
        s[rng() % s.size()] ^= static_cast<char>(1u << (rng() % 8));
    }
    try {
      const auto r = read_bytes(s, "fuzz.las");
      EXPECT_LE(r.cloud.size(), s.size() / 20);  // never more points than bytes allow
      ++read;
    } catch (const ReadError&) {
      ++refused;
    }
  }
  EXPECT_GT(refused, 1000);
  EXPECT_GT(read, 100);  // flips inside coordinates still read
}
