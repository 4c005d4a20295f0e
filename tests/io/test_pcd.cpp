// PCD reader and writer: round trips of every encoding and attribute combination with
// grid coordinates, hand-written files (field orders and types, COUNT > 1, padding,
// CRLF, hand-encoded LZF), and a hostile-input table whose messages are checked.
//
// Zero points: a valid header stating 0 points reads as an empty cloud with
// declared_points 0 (consumers that need points refuse it).

#include <gtest/gtest.h>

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

std::string write_bytes(const PointCloud& c, PcdEncoding e) {
  const fs::path p =
      fs::temp_directory_path() / ("adit_test_pcd_" + std::to_string(getpid()) + ".pcd");
  WriteOptions o;
  o.pcd = e;
  write_cloud(p, c, Format::pcd, o);
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(p);
  return ss.str();
}

ReadResult read_str(const std::string& s, const std::string& name = "test.pcd") {
  return read_cloud(std::as_bytes(std::span(s.data(), s.size())), name, Format::pcd);
}

// The ReadError message for `s`, or "" when it reads.
std::string error_of(const std::string& s, const std::string& name = "hostile.pcd") {
  try {
    read_str(s, name);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "";
}

template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

std::string header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& count, std::uint64_t points, const std::string& data) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " +
         size + "\nTYPE " + type + "\nCOUNT " + count + "\nWIDTH " + std::to_string(points) +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " +
         data + "\n";
}

// A valid LZF stream made of literal runs only (ctrl byte = run length - 1, <= 31),
// written here independently of liblzf.
std::string lzf_literal(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out += static_cast<char>(n - 1);
    out += raw.substr(i, n);
  }
  return out;
}

std::string compressed_body(const std::string& raw) {
  const std::string block = lzf_literal(raw);
  std::string s;
  put<std::uint32_t>(s, static_cast<std::uint32_t>(block.size()));
  put<std::uint32_t>(s, static_cast<std::uint32_t>(raw.size()));
  return s + block;
}

// A small valid binary file: 5 points of x y z intensity.
std::string small_binary(std::size_t points = 5) {
  std::string s = header("x y z intensity", "4 4 4 4", "F F F F", "1 1 1 1", points, "binary");
  for (std::size_t i = 0; i < points; ++i)
    for (float v : {1.0f + i, 2.0f * i, -3.5f, 10.f + i}) put(s, v);
  return s;
}

}  // namespace

TEST(Pcd, RoundTripsEveryEncodingAndAttributeSetKeepingMillimetres) {
  for (const auto e : {PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed}) {
    for (unsigned attrs : {0u, 1u, 2u, 4u, 8u, 15u}) {
      for (const bool zero : {false, true}) {
        SCOPED_TRACE("encoding " + std::to_string(static_cast<int>(e)) + " attrs " +
                     std::to_string(attrs) + (zero ? " zero origin" : " grid origin"));
        const PointCloud c = grid_cloud(300, zero, attrs, 11 + attrs);
        const std::string bytes = write_bytes(c, e);
        // The header says which coordinate type was chosen: F 4 offsets only at origin zero.
        EXPECT_NE(bytes.find(zero ? "SIZE 4 4 4" : "SIZE 8 8 8"), std::string::npos);
        const ReadResult r = read_str(bytes);
        ASSERT_EQ(r.cloud.size(), c.size());
        EXPECT_EQ(r.declared_points, c.size());
        EXPECT_EQ(r.dropped_nonfinite, 0u);
        double worst = 0.0;
        for (std::size_t i = 0; i < c.size(); ++i)
          worst = std::max(worst, (r.cloud.absolute(i) - c.absolute(i)).cwiseAbs().maxCoeff());
        EXPECT_LT(worst, 1e-3);
        if (!zero) {
          EXPECT_NEAR(r.cloud.absolute(0).x(), c.absolute(0).x(), 1e-3);
          EXPECT_GT(r.cloud.absolute(0).x(), 212000.0);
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

TEST(Pcd, DetectsAndReadsFromAFilePath) {
  const PointCloud c = grid_cloud(50, false, 1, 3);
  const fs::path p =
      fs::temp_directory_path() / ("adit_test_pcd_path_" + std::to_string(getpid()) + ".pcd");
  write_cloud(p, c);  // format from the extension
  const ReadResult r = read_cloud(p);
  fs::remove(p);
  EXPECT_EQ(r.format, Format::pcd);
  EXPECT_EQ(r.encoding, "binary");
  EXPECT_EQ(r.fields, (std::vector<std::string>{"x", "y", "z", "intensity"}));
  ASSERT_EQ(r.cloud.size(), 50u);
  EXPECT_NEAR((r.cloud.absolute(49) - c.absolute(49)).norm(), 0.0, 1e-3);
}

TEST(Pcd, ReadsAnyFieldOrderTypesPaddingAndIntegerNanosecondTime) {
  // intensity U1, z F8, 3 bytes of '_' padding, y I4, x F4, ring U2, t U4 (ns), label U1.
  std::string s = header("intensity z _ y x ring t label", "1 8 1 4 4 2 4 1", "U F U I F U U U",
                         "1 1 3 1 1 1 1 1", 3, "binary");
  for (int i = 0; i < 3; ++i) {
    put<std::uint8_t>(s, static_cast<std::uint8_t>(200 + i));
    put<double>(s, 598765.432 + i);
    s.append("\x7f\x7f\x7f", 3);
    put<std::int32_t>(s, -7 - i);
    put<float>(s, 0.5f * static_cast<float>(i));
    put<std::uint16_t>(s, static_cast<std::uint16_t>(30 + i));
    put<std::uint32_t>(s, 250000000u * static_cast<unsigned>(i));
    put<std::uint8_t>(s, static_cast<std::uint8_t>(2 + i));
  }
  const ReadResult r = read_str(s);
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.fields.size(), 8u);
  for (int i = 0; i < 3; ++i) {
    const auto a = r.cloud.absolute(static_cast<std::size_t>(i));
    EXPECT_NEAR(a.x(), 0.5 * i, 1e-9);
    EXPECT_NEAR(a.y(), -7.0 - i, 1e-9);
    EXPECT_NEAR(a.z(), 598765.432 + i, 1e-4);
    EXPECT_EQ(r.cloud.intensity[static_cast<std::size_t>(i)], 200.0f + i);
    EXPECT_EQ(r.cloud.ring[static_cast<std::size_t>(i)], 30 + i);
    EXPECT_NEAR(r.cloud.time[static_cast<std::size_t>(i)], 0.25 * i, 1e-12);
    EXPECT_EQ(r.cloud.classification[static_cast<std::size_t>(i)], 2 + i);
  }
}

TEST(Pcd, SkipsCountGreaterThanOneFieldsInEveryEncoding) {
  // x y z normal[3] curvature: the normal must be skipped as 3 values.
  const std::string fields = "x normal y z curvature";
  std::string raw_points;  // point-major binary
  std::string ascii;
  for (int i = 0; i < 4; ++i) {
    const float vals[7] = {1.f * i, 0.1f, 0.2f, 0.3f, 10.f + i, -20.f - i, 0.05f};
    for (float v : vals) put(raw_points, v);
    for (int k = 0; k < 7; ++k) ascii += (k ? " " : "") + std::to_string(vals[k]);
    ascii += "\n";
  }
  std::string field_major;
  const int offsets[5][2] = {{0, 1}, {1, 3}, {4, 1}, {5, 1}, {6, 1}};  // first value, count
  for (const auto& f : offsets)
    for (int i = 0; i < 4; ++i)
      field_major += raw_points.substr(static_cast<std::size_t>(i * 28 + f[0] * 4),
                                       static_cast<std::size_t>(f[1] * 4));
  const std::string sizes = "4 4 4 4 4", types = "F F F F F", counts = "1 3 1 1 1";
  for (const std::string& file : {header(fields, sizes, types, counts, 4, "ascii") + ascii,
                                  header(fields, sizes, types, counts, 4, "binary") + raw_points,
                                  header(fields, sizes, types, counts, 4, "binary_compressed") +
                                      compressed_body(field_major)}) {
    const ReadResult r = read_str(file);
    ASSERT_EQ(r.cloud.size(), 4u) << file.substr(0, 300);
    for (int i = 0; i < 4; ++i) {
      const auto a = r.cloud.absolute(static_cast<std::size_t>(i));
      EXPECT_NEAR(a.x(), 1.0 * i, 1e-6);
      EXPECT_NEAR(a.y(), 10.0 + i, 1e-6);
      EXPECT_NEAR(a.z(), -20.0 - i, 1e-6);
    }
  }
}

TEST(Pcd, ToleratesCrlfCommentsOldVersionsAndTrailingBlankLines) {
  const std::string s =
      "# .PCD v.5 - Point Cloud Data file format\r\n# a comment\r\nVERSION .5\r\nFIELDS x y "
      "z\r\nSIZE 4 4 4\r\nTYPE F F F\r\nCOUNT 1 1 1\r\nWIDTH 2\r\nHEIGHT 1\r\nPOINTS 2\r\nDATA "
      "ascii\r\n1.5 2.5 3.5\r\n\r\n-1 +2 nan\r\n  \r\n";
  const ReadResult r = read_str(s);
  EXPECT_EQ(r.declared_points, 2u);
  ASSERT_EQ(r.cloud.size(), 1u);
  EXPECT_EQ(r.dropped_nonfinite, 1u);
  EXPECT_NEAR(r.cloud.absolute(0).z(), 3.5, 1e-9);
}

TEST(Pcd, AcceptsPclStyleZeroPaddingButNotMore) {
  std::string s = small_binary();
  EXPECT_EQ(read_str(s + std::string(3000, '\0')).cloud.size(), 5u);
  EXPECT_NE(error_of(s + std::string(5000, '\0')).find("more than a page of zero padding"),
            std::string::npos);
}

TEST(Pcd, DropsAndCountsNonFinitePoints) {
  std::string s = header("x y z", "4 4 4", "F F F", "1 1 1", 4, "binary");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (float v : {1.f, 2.f, 3.f, nan, 0.f, 0.f, 4.f, -inf, 1.f, 5.f, 6.f, 7.f}) put(s, v);
  const ReadResult r = read_str(s);
  EXPECT_EQ(r.declared_points, 4u);
  EXPECT_EQ(r.dropped_nonfinite, 2u);
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_NEAR(r.cloud.absolute(1).x(), 5.0, 1e-9);
}

TEST(Pcd, ZeroPointsIsAnEmptyCloudInEveryEncoding) {
  for (const auto e : {PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed}) {
    const ReadResult r = read_str(write_bytes(PointCloud{}, e));
    EXPECT_TRUE(r.cloud.empty());
    EXPECT_EQ(r.declared_points, 0u);
  }
}

TEST(Pcd, EveryTruncationOfSmallFilesIsRefused) {
  const PointCloud c = grid_cloud(6, false, 15, 5);
  for (const auto e : {PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed}) {
    const std::string full = write_bytes(c, e);
    ASSERT_EQ(read_str(full).cloud.size(), 6u);
    for (std::size_t cut = 0; cut < full.size(); ++cut) {
      const std::string msg = error_of(full.substr(0, cut), "cut.pcd");
      EXPECT_EQ(msg.rfind("cut.pcd: ", 0), 0u)
          << "encoding " << static_cast<int>(e) << " cut at " << cut << " of " << full.size()
          << " was accepted or badly named: '" << msg << "'";
    }
  }
}

struct HostileCase {
  const char* what;
  std::string file;
  std::vector<std::string> expect;  // substrings of the message
};

TEST(Pcd, HostileTable) {
  const std::string xyz = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  const std::string good_binary = small_binary();
  std::string shorter = good_binary;
  shorter.resize(shorter.size() - 10);
  std::string bigger_count = small_binary(5);
  bigger_count.replace(bigger_count.find("WIDTH 5"), 7, "WIDTH 6");
  bigger_count.replace(bigger_count.find("POINTS 5"), 8, "POINTS 6");
  std::string smaller_count = small_binary(5);
  smaller_count.replace(smaller_count.find("WIDTH 5"), 7, "WIDTH 4");
  smaller_count.replace(smaller_count.find("POINTS 5"), 8, "POINTS 4");

  const std::string compressed =
      write_bytes(grid_cloud(20, true, 0, 9), PcdEncoding::binary_compressed);
  const std::size_t body = compressed.find("binary_compressed\n") + 18;
  std::string huge_uncompressed = compressed;
  const std::uint32_t big = 0xFFFFFFF0u;
  std::memcpy(huge_uncompressed.data() + body + 4, &big, 4);
  std::string wrong_uncompressed = compressed;
  const std::uint32_t off_by_4 = 20 * 12 - 4;
  std::memcpy(wrong_uncompressed.data() + body + 4, &off_by_4, 4);
  std::string long_block = compressed;
  const std::uint32_t claim = 100000;
  std::memcpy(long_block.data() + body, &claim, 4);
  std::string garbage_block = compressed;
  for (std::size_t i = body + 8; i < garbage_block.size(); ++i) garbage_block[i] = '\xff';
  std::string trailing_compressed = compressed + "junk";

  const std::string ascii = header("x y z", "4 4 4", "F F F", "1 1 1", 3, "ascii");
  const std::string tera = "WIDTH 1000000000000\nHEIGHT 1\nPOINTS 1000000000000\n";

  const std::vector<HostileCase> cases = {
      {"binary shorter than POINTS", shorter, {"hostile.pcd: ", "short", "10 bytes missing"}},
      {"POINTS overstates", bigger_count, {"short", "16 bytes missing"}},
      {"POINTS understates", smaller_count, {"16 bytes of data beyond the stated points"}},
      {"POINTS vs WIDTH x HEIGHT",
       "VERSION 0.7\n" + xyz + "WIDTH 10\nHEIGHT 2\nPOINTS 21\nDATA binary\n",
       {"POINTS 21 disagrees with WIDTH 10 x HEIGHT 2 = 20"}},
      {"10^12 points binary",
       "VERSION 0.7\n" + xyz + tera + "DATA binary\n" + std::string(120, '\1'),
       {"short", "12000000000000 bytes"}},
      {"10^12 points ascii",
       "VERSION 0.7\n" + xyz + tera + "DATA ascii\n1 2 3\n",
       {"POINTS 1000000000000 cannot fit"}},
      {"10^12 points compressed",
       "VERSION 0.7\n" + xyz + tera + "DATA binary_compressed\n" + compressed.substr(body),
       {"disagrees with POINTS 1000000000000"}},
      {"WIDTH x HEIGHT overflows",
       "VERSION 0.7\n" + xyz + "WIDTH 10000000000\nHEIGHT 10000000000\nDATA binary\n",
       {"overflows"}},
      {"uncompressed size beyond LZF expansion", huge_uncompressed, {"cannot come from", "LZF"}},
      {"uncompressed size vs points",
       wrong_uncompressed,
       {"uncompressed size 236 disagrees with POINTS 20"}},
      {"LZF block longer than file", long_block, {"claims 100000 bytes"}},
      {"corrupt LZF block", garbage_block, {"LZF block is corrupt"}},
      {"junk after LZF block", trailing_compressed, {"4 bytes of data after the LZF block"}},
      {"unknown type",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
       {"field 'z' has TYPE F SIZE 2", "not a known type"}},
      {"unknown type letter",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F Q F\nWIDTH 1\nDATA ascii\n1 2 3\n",
       {"field 'y' has TYPE Q"}},
      {"missing z",
       "VERSION 0.7\nFIELDS x y intensity\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
       {"no 'z' field", "x, y and z are required"}},
      {"SIZE count mismatch",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
       {"SIZE has 2 entries but FIELDS has 3"}},
      {"absurd COUNT",
       "VERSION 0.7\n" + xyz + "COUNT 1 1 99999999999\nWIDTH 1\nDATA binary\n",
       {"COUNT '99999999999'"}},
      {"ascii COUNT beyond the data",
       "VERSION 0.7\nFIELDS x y z n\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 16777216\nWIDTH "
       "1\nDATA ascii\n1 2 3\n",
       {"16777219 values per point"}},
      {"ascii too few values", ascii + "1 2 3\n4 5\n6 7 8\n", {"line 13", "2 values, expected 3"}},
      {"ascii non-number", ascii + "1 2 3\n4 5 6\n7 x8 9\n", {"line 14", "'x8' is not a number"}},
      {"ascii too many lines",
       ascii + "1 2 3\n4 5 6\n7 8 9\n1 1 1\n",
       {"line 15", "data beyond the POINTS 3"}},
      {"ascii too few lines", ascii + "1 2 3\n4 5 6\n", {"ends after 2 of POINTS 3"}},
      {"ascii cut last line", ascii + "1 2 3\n4 5 6\n7 8 9", {"no line end", "truncated"}},
      {"unknown DATA",
       "VERSION 0.7\n" + xyz + "WIDTH 1\nDATA bzip2\n",
       {"unknown DATA encoding 'bzip2'"}},
      {"no DATA line", "VERSION 0.7\n" + xyz + "WIDTH 1\n", {"no DATA line"}},
      {"unknown keyword",
       "VERSION 0.7\n" + xyz + "COLOUR red\nWIDTH 1\nDATA ascii\n",
       {"line 5", "unknown keyword 'COLOUR'"}},
      {"duplicate keyword",
       "VERSION 0.7\n" + xyz + "WIDTH 1\nWIDTH 1\nDATA ascii\n",
       {"duplicate WIDTH"}},
      {"negative WIDTH",
       "VERSION 0.7\n" + xyz + "WIDTH -1\nDATA ascii\n",
       {"WIDTH '-1' is not a non-negative integer"}},
      {"wrong magic (a PLY file)",
       "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n",
       {"unknown keyword 'ply'"}},
      {"no WIDTH or POINTS", "VERSION 0.7\n" + xyz + "DATA ascii\n", {"neither WIDTH nor POINTS"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string msg = error_of(c.file);
    ASSERT_FALSE(msg.empty()) << "accepted";
    EXPECT_EQ(msg.rfind("hostile.pcd: ", 0), 0u) << msg;
    for (const auto& part : c.expect) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

TEST(Pcd, RandomBytesAndBitFlipsOnlyEverRaiseReadError) {
  std::mt19937_64 rng(20261214);
  for (int trial = 0; trial < 300; ++trial) {
    std::string s(1 + rng() % 1500, '\0');
    for (auto& ch : s) ch = static_cast<char>(rng());
    EXPECT_FALSE(error_of(s).empty());
    // Random bytes behind a valid header are also refused unless they fit exactly.
    EXPECT_FALSE(error_of(header("x y z", "4 4 4", "F F F", "1 1 1", 1000, "binary") + s).empty());
  }
  const PointCloud c = grid_cloud(30, false, 15, 8);
  for (const auto e : {PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed}) {
    const std::string full = write_bytes(c, e);
    for (int trial = 0; trial < 300; ++trial) {
      std::string s = full;
      for (int k = 0; k < 1 + trial % 3; ++k) s[rng() % s.size()] = static_cast<char>(rng());
      try {
        const ReadResult r = read_str(s);
        EXPECT_LE(r.cloud.size(), r.declared_points);
      } catch (const ReadError& err) {
        EXPECT_EQ(std::string(err.what()).rfind("test.pcd: ", 0), 0u);
      }  // any other exception fails the test
    }
  }
}
