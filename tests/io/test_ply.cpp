// PLY reader and writer: round trips of every encoding, coordinate type and attribute
// set with grid coordinates, hand-written files (property types and order, extra
// elements and list properties, CRLF, big-endian), and a hostile-input table.
//
// Zero vertices: a valid header with "element vertex 0" reads as an empty cloud with
// declared_points 0 (consumers that need points refuse it).

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "adit/io/read.hpp"
#include "adit/io/write.hpp"

namespace fs = std::filesystem;
using adit::PointCloud;
using namespace adit::io;

namespace {

PointCloud grid_cloud(std::size_t n, bool zero_origin, unsigned attrs, unsigned seed) {
  PointCloud c;
  if (!zero_origin) c.origin = {212345.678, 598765.432, -412.25};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-60.f, 60.f);
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(u(rng), u(rng), u(rng) * 0.1f);
    if (attrs & 1) c.intensity.push_back(static_cast<float>(i) * 1.25f + 0.1f);
    if (attrs & 2) c.time.push_back(1.7e9 + 0.000123 * static_cast<double>(i));
    if (attrs & 4) c.ring.push_back(static_cast<std::uint16_t>(i % 128));
    if (attrs & 8) c.classification.push_back(static_cast<std::uint8_t>(i % 250));
  }
  return c;
}

std::string write_bytes(const PointCloud& c, PlyEncoding e, bool dbl) {
  const fs::path p =
      fs::temp_directory_path() / ("adit_test_ply_" + std::to_string(getpid()) + ".ply");
  WriteOptions o;
  o.ply = e;
  o.ply_double = dbl;
  write_cloud(p, c, Format::ply, o);
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(p);
  return ss.str();
}

ReadResult read_str(const std::string& s, const std::string& name = "test.ply") {
  return read_cloud(std::as_bytes(std::span(s.data(), s.size())), name, Format::ply);
}

std::string error_of(const std::string& s, const std::string& name = "hostile.ply") {
  try {
    read_str(s, name);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "";
}

template <class T>
void put(std::string& s, T v, bool big = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

const PlyEncoding kEncodings[] = {PlyEncoding::ascii, PlyEncoding::binary_little_endian,
                                  PlyEncoding::binary_big_endian};

}  // namespace

TEST(Ply, RoundTripsEveryEncodingCoordinateTypeAndAttributeSet) {
  for (const auto e : kEncodings) {
    for (const bool dbl : {true, false}) {
      for (unsigned attrs : {0u, 1u, 2u, 4u, 8u, 15u}) {
        for (const bool zero : {false, true}) {
          SCOPED_TRACE("encoding " + std::to_string(static_cast<int>(e)) +
                       (dbl ? " double" : " float") + " attrs " + std::to_string(attrs) +
                       (zero ? " zero origin" : " grid origin"));
          const PointCloud c = grid_cloud(300, zero, attrs, 21 + attrs);
          const std::string bytes = write_bytes(c, e, dbl);
          EXPECT_NE(bytes.find(dbl ? "property double x" : "property float x"), std::string::npos);
          const ReadResult r = read_str(bytes);
          ASSERT_EQ(r.cloud.size(), c.size());
          EXPECT_EQ(r.declared_points, c.size());
          double worst = 0.0;
          for (std::size_t i = 0; i < c.size(); ++i)
            worst = std::max(worst, (r.cloud.absolute(i) - c.absolute(i)).cwiseAbs().maxCoeff());
          EXPECT_LT(worst, 1e-3);
          if (!zero) {
            EXPECT_GT(r.cloud.absolute(0).y(), 598000.0);
          }
          ASSERT_EQ(r.cloud.has_intensity(), c.has_intensity());
          ASSERT_EQ(r.cloud.has_time(), c.has_time());
          ASSERT_EQ(r.cloud.has_ring(), c.has_ring());
          ASSERT_EQ(r.cloud.has_classification(), c.has_classification());
          for (std::size_t i = 0; i < c.size(); ++i) {
            if (c.has_intensity()) {
              EXPECT_FLOAT_EQ(r.cloud.intensity[i], c.intensity[i]);
            }
            if (c.has_time()) {
              EXPECT_DOUBLE_EQ(r.cloud.time[i], c.time[i]);
            }
            if (c.has_ring()) {
              EXPECT_EQ(r.cloud.ring[i], c.ring[i]);
            }
            if (c.has_classification()) {
              EXPECT_EQ(r.cloud.classification[i], c.classification[i]);
            }
          }
        }
      }
    }
  }
}

TEST(Ply, FloatOffsetsStoreTheOriginInAComment) {
  const PointCloud c = grid_cloud(10, false, 0, 4);
  const std::string bytes = write_bytes(c, PlyEncoding::binary_little_endian, false);
  EXPECT_NE(bytes.find("comment adit_origin 212345.678 598765.432 -412.25\n"), std::string::npos);
  const ReadResult r = read_str(bytes);
  EXPECT_NEAR(r.cloud.absolute(3).x(), c.absolute(3).x(), 1e-3);
}

TEST(Ply, ReadsAnyPropertyTypesOrderExtraElementsAndLists) {
  // Binary little-endian: a face element before the vertices, vertex properties in odd
  // order and types with a list among them, a range_grid element after.
  std::string s =
      "ply\nformat binary_little_endian 1.0\ncomment made by hand\nobj_info scanner 3\n"
      "element face 2\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
      "element vertex 3\nproperty uchar red\nproperty double z\nproperty list ushort float "
      "junk\nproperty int16 y\nproperty float32 x\nproperty uint16 ring\nproperty float64 "
      "scalar_GpsTime\nproperty float scalar_Intensity\nproperty uint8 class\n"
      "element range_grid 4\nproperty list uchar int vertex_indices\nend_header\n";
  put<std::uint8_t>(s, 3);
  for (int k : {0, 1, 2}) put<std::int32_t>(s, k);
  put<std::uint8_t>(s, 9);
  put<std::uint8_t>(s, 0);  // an empty list
  put<std::uint8_t>(s, 9);
  for (int i = 0; i < 3; ++i) {
    put<std::uint8_t>(s, 255);
    put<double>(s, -350.125 - i);
    put<std::uint16_t>(s, static_cast<std::uint16_t>(i));
    for (int k = 0; k < i; ++k) put<float>(s, 1e30f);
    put<std::int16_t>(s, static_cast<std::int16_t>(-100 * i));
    put<float>(s, 0.25f + static_cast<float>(i));
    put<std::uint16_t>(s, static_cast<std::uint16_t>(7 + i));
    put<double>(s, 1e9 + 0.5 * i);
    put<float>(s, 42.f + static_cast<float>(i));
    put<std::uint8_t>(s, static_cast<std::uint8_t>(6));
  }
  for (int g = 0; g < 4; ++g) {
    put<std::uint8_t>(s, static_cast<std::uint8_t>(g % 2));
    if (g % 2) put<std::int32_t>(s, g);
  }
  const ReadResult r = read_str(s);
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.encoding, "binary_little_endian 1.0");
  EXPECT_EQ(r.fields.front(), "face.vertex_indices");
  for (std::size_t i = 0; i < 3; ++i) {
    const auto a = r.cloud.absolute(i);
    EXPECT_NEAR(a.x(), 0.25 + static_cast<double>(i), 1e-9);
    EXPECT_NEAR(a.y(), -100.0 * static_cast<double>(i), 1e-9);
    EXPECT_NEAR(a.z(), -350.125 - static_cast<double>(i), 1e-6);
    EXPECT_EQ(r.cloud.ring[i], 7 + i);
    EXPECT_DOUBLE_EQ(r.cloud.time[i], 1e9 + 0.5 * static_cast<double>(i));
    EXPECT_EQ(r.cloud.intensity[i], 42.f + static_cast<float>(i));
    EXPECT_EQ(r.cloud.classification[i], 6);
  }
}

TEST(Ply, ReadsBigEndianByHand) {
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty float x\nproperty float "
      "y\nproperty double z\nproperty int intensity\nend_header\n";
  for (int i = 0; i < 2; ++i) {
    put<float>(s, 1.5f + static_cast<float>(i), true);
    put<float>(s, -2.5f, true);
    put<double>(s, 598765.432, true);
    put<std::int32_t>(s, 1000 + i, true);
  }
  const ReadResult r = read_str(s);
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_NEAR(r.cloud.absolute(1).x(), 2.5, 1e-9);
  EXPECT_NEAR(r.cloud.absolute(1).z(), 598765.432, 1e-4);
  EXPECT_EQ(r.cloud.intensity[1], 1001.f);
}

TEST(Ply, ReadsAsciiWithCrlfListsAndExtraElements) {
  const std::string s =
      "ply\r\nformat ascii 1.0\r\ncomment crlf file\r\nelement vertex 3\r\nproperty float "
      "x\r\nproperty float y\r\nproperty float z\r\nproperty uchar red\r\nelement face "
      "1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
      "1 2 3 255\r\n4 5 6 0\r\n\r\n7 8 nan 1\r\n3 0 1 2\r\n";
  const ReadResult r = read_str(s);
  EXPECT_EQ(r.declared_points, 3u);
  EXPECT_EQ(r.dropped_nonfinite, 1u);
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_NEAR(r.cloud.absolute(1).y(), 5.0, 1e-9);
  EXPECT_FALSE(r.cloud.has_intensity());
}

TEST(Ply, ZeroVerticesIsAnEmptyCloudInEveryEncoding) {
  for (const auto e : kEncodings) {
    const ReadResult r = read_str(write_bytes(PointCloud{}, e, true));
    EXPECT_TRUE(r.cloud.empty());
    EXPECT_EQ(r.declared_points, 0u);
  }
}

TEST(Ply, DropsAndCountsNonFiniteBinaryPoints) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  for (float v : {1.f, 2.f, 3.f, std::numeric_limits<float>::infinity(), 0.f, 0.f, 4.f, 5.f,
                  std::numeric_limits<float>::quiet_NaN()})
    put(s, v);
  const ReadResult r = read_str(s);
  EXPECT_EQ(r.dropped_nonfinite, 2u);
  EXPECT_EQ(r.cloud.size(), 1u);
}

TEST(Ply, EveryTruncationOfSmallFilesIsRefused) {
  const PointCloud c = grid_cloud(5, false, 15, 6);
  for (const auto e : kEncodings) {
    for (const bool dbl : {true, false}) {
      const std::string full = write_bytes(c, e, dbl);
      ASSERT_EQ(read_str(full).cloud.size(), 5u);
      for (std::size_t cut = 0; cut < full.size(); ++cut) {
        const std::string msg = error_of(full.substr(0, cut), "cut.ply");
        EXPECT_EQ(msg.rfind("cut.ply: ", 0), 0u)
            << "encoding " << static_cast<int>(e) << " cut at " << cut << " of " << full.size()
            << " was accepted or badly named: '" << msg << "'";
      }
    }
  }
}

TEST(Ply, HostileTable) {
  const std::string head = "ply\nformat binary_little_endian 1.0\n";
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  std::string three;
  for (int i = 0; i < 9; ++i) put<float>(three, static_cast<float>(i + 1));
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 2\n" + xyz + "end_header\n";
  const std::string with_face =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\n" + xyz +
      "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  std::string face_lie = with_face;
  put<float>(face_lie, 1.f);
  put<float>(face_lie, 2.f);
  put<float>(face_lie, 3.f);
  put<std::uint32_t>(face_lie, 4000000000u);
  put<std::int32_t>(face_lie, 1);

  struct Case {
    const char* what;
    std::string file;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {"binary short",
       head + "element vertex 3\n" + xyz + "end_header\n" + three.substr(0, 30),
       {"hostile.ply: ", "short", "6 missing"}},
      {"count overstates",
       head + "element vertex 4\n" + xyz + "end_header\n" + three,
       {"4 'vertex' items x 12 bytes need 48 bytes", "12 missing"}},
      {"count understates",
       head + "element vertex 2\n" + xyz + "end_header\n" + three,
       {"12 bytes beyond the last element"}},
      {"10^12 vertices",
       head + "element vertex 1000000000000\n" + xyz + "end_header\n" + three,
       {"1000000000000 'vertex' items", "short"}},
      {"10^12 faces with lists",
       head + "element vertex 3\n" + xyz +
           "element face 1000000000000\nproperty list uchar int vertex_indices\nend_header\n" +
           three + std::string(40, '\0'),
       {"file ends inside a PLY list count"}},
      {"list count beyond the file", face_lie, {"claims 4000000000 entries", "truncated"}},
      {"ascii 10^12 vertices",
       "ply\nformat ascii 1.0\nelement vertex 1000000000000\n" + xyz + "end_header\n1 2 3\n",
       {"ends after 1 of 1000000000000 'vertex' items"}},
      {"ascii too few values", ascii + "1 2 3\n4 5\n", {"line 9", "too few values", "'z'"}},
      {"ascii too many values", ascii + "1 2 3\n4 5 6 7\n", {"line 9", "4 values, expected 3"}},
      {"ascii non-number", ascii + "1 2 3\n4 five 6\n", {"line 9", "'five' is not a number"}},
      {"ascii extra lines",
       ascii + "1 2 3\n4 5 6\n7 8 9\n",
       {"line 10", "beyond the last element"}},
      {"ascii missing lines", ascii + "1 2 3\n", {"ends after 1 of 2 'vertex' items"}},
      {"ascii cut last line", ascii + "1 2 3\n4 5 6", {"no line end", "truncated"}},
      {"ascii bad list count",
       "ply\nformat ascii 1.0\nelement vertex 1\n" + xyz +
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n1 2 3\n5 1 2\n",
       {"list 'vertex_indices' count '5'"}},
      {"unknown property type",
       head + "element vertex 1\nproperty float x\nproperty half y\n",
       {"line 5", "unknown property type 'half'"}},
      {"float list count",
       head + "element vertex 1\n" + xyz +
           "element face 1\nproperty list float int vertex_indices\nend_header\n",
       {"list count type 'float' is not an integer type"}},
      {"missing z",
       head + "element vertex 1\nproperty float x\nproperty float y\nend_header\n" +
           three.substr(0, 8),
       {"no 'z' property"}},
      {"list coordinate",
       head + "element vertex 1\nproperty float x\nproperty float y\nproperty "
              "list uchar float z\nend_header\n",
       {"'z' is a list"}},
      {"no vertex element",
       head + "element face 0\nproperty list uchar int vertex_indices\nend_header\n",
       {"no 'vertex' element"}},
      {"no format line", "ply\nelement vertex 0\n" + xyz + "end_header\n", {"no format line"}},
      {"unknown format",
       "ply\nformat binary_middle_endian 1.0\n",
       {"unknown format 'binary_middle_endian'"}},
      {"no end_header", head + "element vertex 1\n" + xyz, {"no end_header"}},
      {"property before element",
       head + "property float x\nend_header\n",
       {"property before any element"}},
      {"negative count",
       head + "element vertex -3\n",
       {"count '-3' is not a non-negative integer"}},
      {"unknown keyword", head + "elephant vertex 1\n", {"line 3", "unknown keyword 'elephant'"}},
      {"wrong magic (a PCD file)", "VERSION 0.7\nFIELDS x y z\n", {"not a PLY file"}},
      {"bad adit_origin",
       head + "comment adit_origin 1 2\nelement vertex 0\n" + xyz + "end_header\n",
       {"adit_origin' takes three numbers"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string msg = error_of(c.file);
    ASSERT_FALSE(msg.empty()) << "accepted";
    EXPECT_EQ(msg.rfind("hostile.ply: ", 0), 0u) << msg;
    for (const auto& part : c.expect) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

TEST(Ply, RandomBytesAndBitFlipsOnlyEverRaiseReadError) {
  std::mt19937_64 rng(777);
  for (int trial = 0; trial < 300; ++trial) {
    std::string s(1 + rng() % 1500, '\0');
    for (auto& ch : s) ch = static_cast<char>(rng());
    EXPECT_FALSE(error_of(s).empty());
    if (trial % 2)
      s = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float "
          "y\nproperty float z\nend_header\n" +
          s;
    EXPECT_FALSE(error_of(s).empty());
  }
  const PointCloud c = grid_cloud(30, false, 15, 8);
  for (const auto e : kEncodings) {
    const std::string full = write_bytes(c, e, e != PlyEncoding::binary_big_endian);
    for (int trial = 0; trial < 300; ++trial) {
      std::string s = full;
      for (int k = 0; k < 1 + trial % 3; ++k) s[rng() % s.size()] = static_cast<char>(rng());
      try {
        const ReadResult r = read_str(s);
        EXPECT_LE(r.cloud.size(), r.declared_points);
      } catch (const ReadError& err) {
        EXPECT_EQ(std::string(err.what()).rfind("test.ply: ", 0), 0u);
      }
    }
  }
}
