// XYZ / CSV / TXT / PTS reader and writer: separators, header names, comments, CRLF,
// Leica PTS counts, refusals naming the line, NaN/Inf dropped and counted, and the
// writer's round trip of absolute coordinates at 1e7 m.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "adit/io/read.hpp"
#include "adit/io/write.hpp"

namespace fs = std::filesystem;
using namespace adit::io;

namespace {

ReadResult read_text(const std::string& s, const std::string& name = "t.xyz",
                     std::optional<Format> f = Format::xyz) {
  return read_cloud(std::as_bytes(std::span(s.data(), s.size())), name, f);
}

// The ReadError message for `s`, or "accepted".
std::string error_of(const std::string& s, const std::string& name = "bad.xyz") {
  try {
    read_text(s, name);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "accepted";
}

void expect_point(const ReadResult& r, std::size_t i, double x, double y, double z) {
  const Eigen::Vector3d a = r.cloud.absolute(i);
  EXPECT_NEAR(a.x(), x, 1e-6);
  EXPECT_NEAR(a.y(), y, 1e-6);
  EXPECT_NEAR(a.z(), z, 1e-6);
}

}  // namespace

TEST(Xyz, HeaderlessColumnsAreXyzAndAFourthIsIntensity) {
  const auto r =
      read_text("212345.678 598765.432 -350.25 17 99 98\n212346.5\t598766.25\t-349 18\n");
  ASSERT_EQ(r.cloud.size(), 2u);
  expect_point(r, 0, 212345.678, 598765.432, -350.25);
  expect_point(r, 1, 212346.5, 598766.25, -349.0);
  EXPECT_EQ(r.cloud.origin, Eigen::Vector3d(212345.0, 598765.0, -351.0));
  ASSERT_TRUE(r.cloud.has_intensity());
  EXPECT_EQ(r.cloud.intensity[0], 17.f);
  EXPECT_EQ(r.cloud.intensity[1], 18.f);
  EXPECT_FALSE(r.cloud.has_time());
  EXPECT_EQ(r.fields, (std::vector<std::string>{"x", "y", "z", "intensity", "column5", "column6"}));
  EXPECT_EQ(r.declared_points, 2u);
  EXPECT_EQ(r.encoding, "text, whitespace separated");

  const auto plain = read_text("1 2 3\n4 5 6\n");
  EXPECT_FALSE(plain.cloud.has_intensity());
  EXPECT_EQ(plain.fields, (std::vector<std::string>{"x", "y", "z"}));
}

TEST(Xyz, HeaderNamesMapColumnsInAnyOrder) {
  const auto r = read_text(
      "time,Easting,Northing,Height,foo,Intensity,ring,label\r\n"
      "10.5,212345.678,598765.432,-350.25,x,7,3,2\r\n"
      "11.25, 212345.0 ,598765.0,-350.0,y,8,15,19\r\n");
  ASSERT_EQ(r.cloud.size(), 2u);
  expect_point(r, 0, 212345.678, 598765.432, -350.25);
  expect_point(r, 1, 212345.0, 598765.0, -350.0);
  EXPECT_EQ(r.cloud.time, (std::vector<double>{10.5, 11.25}));
  EXPECT_EQ(r.cloud.intensity, (std::vector<float>{7.f, 8.f}));
  EXPECT_EQ(r.cloud.ring, (std::vector<std::uint16_t>{3, 15}));
  EXPECT_EQ(r.cloud.classification, (std::vector<std::uint8_t>{2, 19}));
  EXPECT_EQ(r.fields.size(), 8u);
  EXPECT_EQ(r.encoding, "text, comma separated");

  const auto upper = read_text("X,Y,Z,classification\n1,2,3,6\n");
  EXPECT_EQ(upper.cloud.classification, (std::vector<std::uint8_t>{6}));
  const auto bom = read_text("\xEF\xBB\xBFx;y;z\n1;2;3\n");
  EXPECT_EQ(bom.cloud.size(), 1u);
  const auto units = read_text("\"x [m]\" \"y [m]\" \"z (m)\" intensity\n1 2 3 4\n");
  EXPECT_EQ(units.cloud.intensity, (std::vector<float>{4.f}));
}

TEST(Xyz, SemicolonsTabsCommentsAndBlankLines) {
  const auto r = read_text(
      "# exported by a survey tool\n"
      "// another comment\n"
      "\n"
      "1,5;2,25;3\n"  // semicolons with decimal commas
      "   \t  \n"
      "4;5;6.5\n");
  ASSERT_EQ(r.cloud.size(), 2u);
  expect_point(r, 0, 1.5, 2.25, 3.0);
  expect_point(r, 1, 4.0, 5.0, 6.5);
  EXPECT_EQ(r.encoding, "text, semicolon separated");
  const auto tabs = read_text("1\t2\t3\r\n+4\t-5e1\t6E-1\r\n");
  ASSERT_EQ(tabs.cloud.size(), 2u);
  expect_point(tabs, 1, 4.0, -50.0, 0.6);
}

TEST(Xyz, LeicaPtsCountsAreChecked) {
  const auto r =
      read_text("3\n1 2 3 -100 10 20 30\n4 5 6 -90 10 20 30\n7 8 9 -80 1 2 3\n", "scan.pts");
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_EQ(r.declared_points, 3u);
  EXPECT_EQ(r.encoding, "Leica PTS");
  EXPECT_EQ(r.cloud.intensity[2], -80.f);
  // Several scans, each with its own count.
  const auto two = read_text("1\n1 2 3\n2\n4 5 6\n7 8 9\n", "two.pts");
  EXPECT_EQ(two.cloud.size(), 3u);
  EXPECT_EQ(two.declared_points, 3u);

  EXPECT_NE(error_of("4\n1 2 3\n4 5 6\n7 8 9\n", "high.pts")
                .find("high.pts: the PTS count on line 1 promises 1 more points than the file "
                      "holds"),
            std::string::npos);
  EXPECT_NE(error_of("2\n1 2 3\n4 5 6\n7 8 9\n", "low.pts")
                .find("low.pts: line 4: more points than the PTS count of 2 (line 1) states"),
            std::string::npos);
  EXPECT_NE(error_of("1000000000000\n1 2 3\n", "huge.pts").find("promises 999999999999 more"),
            std::string::npos);
}

TEST(Xyz, MalformedLinesAreRefusedNamingTheLine) {
  EXPECT_EQ(error_of("1 2 3\n4 5 6\n7 8\n"), "bad.xyz: line 3 has 2 values, needs 3");
  EXPECT_EQ(error_of("x,y,z,intensity\n1,2,3,4\n1,2,3\n"), "bad.xyz: line 3 has 3 values, needs 4");
  EXPECT_EQ(error_of("1 2 3\n4 five 6\n"), "bad.xyz: line 2, column 2: 'five' is not a number");
  EXPECT_EQ(error_of("1 2 3\n4 5 6x\n"), "bad.xyz: line 2, column 3: '6x' is not a number");
  EXPECT_EQ(error_of("x,y,z\n1,,3\n"), "bad.xyz: line 2, column 2: '' is not a number");
  EXPECT_NE(error_of("x y z ring\n1 2 3 1.5\n").find("line 2: ring 1.5"), std::string::npos);
  EXPECT_NE(error_of("x y z class\n1 2 3 300\n").find("line 2: classification 300"),
            std::string::npos);
  EXPECT_NE(error_of("hello world, this is prose\nand not points\n")
                .find("bad.xyz: line 1: neither numbers nor a header naming x, y and z"),
            std::string::npos);
  EXPECT_NE(error_of("x y intensity\n1 2 3\n").find("neither numbers nor a header"),
            std::string::npos);
  EXPECT_EQ(error_of("x y z\nx y z\n"), "bad.xyz: line 2, column 1: 'x' is not a number");
  EXPECT_NE(error_of("# only\n// comments\n\n").find("no points and no header"), std::string::npos);
  EXPECT_NE(error_of(std::string("1 2 3\n4 5\0 6\n", 13)).find("NUL bytes"), std::string::npos);
}

TEST(Xyz, NonFiniteCoordinatesAreDroppedAndCounted) {
  const auto r = read_text("1 2 3\nnan 2 3\n4 inf 6\n7 8 -inf\n9 10 11\n");
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.dropped_nonfinite, 3u);
  EXPECT_EQ(r.declared_points, 5u);
  expect_point(r, 1, 9, 10, 11);
}

TEST(Xyz, HeaderOnlyIsZeroPoints) {
  const auto r = read_text("x y z intensity\n");
  EXPECT_TRUE(r.cloud.empty());
  EXPECT_EQ(r.declared_points, 0u);
  const auto pts = read_text("0\n", "empty.pts");
  EXPECT_TRUE(pts.cloud.empty());
}

TEST(Xyz, WriterKeepsAbsoluteCoordinatesAt1e7Metres) {
  adit::PointCloud c;
  c.origin = {512345.0, 9999999.0, 1234.0};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-500.f, 500.f);
  for (int i = 0; i < 200; ++i) {
    c.points.emplace_back(u(rng), u(rng), u(rng));
    c.intensity.push_back(u(rng));
    c.time.push_back(1.7e9 + i * 1e-4);
    c.ring.push_back(static_cast<std::uint16_t>(i % 128));
    c.classification.push_back(static_cast<std::uint8_t>(i % 256));
  }
  const fs::path path =
      fs::temp_directory_path() / ("adit_test_xyz_" + std::to_string(getpid()) + ".xyz");
  write_cloud(path, c);  // format from the extension
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "x y z intensity time ring classification");
  in.close();
  const ReadResult r = read_cloud(path);  // detected as text
  fs::remove(path);
  ASSERT_EQ(r.cloud.size(), c.size());
  EXPECT_EQ(r.format, Format::xyz);
  double worst = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    worst = std::max(worst, (r.cloud.absolute(i) - c.absolute(i)).cwiseAbs().maxCoeff());
  EXPECT_LE(worst, 1e-4);  // 0.1 mm at 1e7 m; in fact float steps of the offsets
  EXPECT_EQ(r.cloud.intensity, c.intensity);
  EXPECT_EQ(r.cloud.time, c.time);
  EXPECT_EQ(r.cloud.ring, c.ring);
  EXPECT_EQ(r.cloud.classification, c.classification);
}

TEST(Xyz, DispatchDetectsTextAndACallersFormatOverrides) {
  const std::string text = "1 2 3\n4 5 6\n";
  EXPECT_EQ(read_text(text, "a.txt", std::nullopt).format, Format::xyz);
  const fs::path path =
      fs::temp_directory_path() / ("adit_test_xyz_" + std::to_string(getpid()) + ".las");
  { std::ofstream(path) << text; }
  EXPECT_EQ(read_cloud(path, Format::xyz).cloud.size(), 2u);  // the name, not the extension
  EXPECT_EQ(read_cloud(path).format, Format::xyz);            // detection looks at bytes, not names
  try {
    read_cloud(path, Format::las);
    ADD_FAILURE() << "text read as LAS";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("not a LAS file"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

TEST(XyzHostile, EveryTruncationIsRefusedOrAShorterValidFile) {
  const std::string pts =
      "4\n212345.678 598765.432 -350.25 10\n1.5 2.5 3.5 11\n4 5 6 12\n7 8 9 13\n";
  const std::size_t last_value = pts.rfind(' ') + 1;  // cuts from here on shorten the last number
  for (std::size_t cut = 0; cut < pts.size(); ++cut) {
    SCOPED_TRACE(cut);
    try {
      const auto r = read_text(pts.substr(0, cut), "cut.pts");
      EXPECT_GE(cut, last_value) << "accepted a PTS file missing whole values";
      EXPECT_EQ(r.cloud.size(), 4u);
    } catch (const ReadError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("cut.pts: ", 0), 0u) << e.what();
    }
  }
  const std::string plain = "x y z\n1 2 3\n4 5 6\n";
  for (std::size_t cut = 0; cut < plain.size(); ++cut) {
    try {
      const auto r = read_text(plain.substr(0, cut), "cut.xyz");
      EXPECT_LE(r.cloud.size(), 2u);
      for (std::size_t i = 0; i < r.cloud.size(); ++i)
        EXPECT_NEAR(r.cloud.absolute(i).x(), 1.0 + 3.0 * static_cast<double>(i), 1e-9);
    } catch (const ReadError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("cut.xyz: ", 0), 0u) << e.what();
    }
  }
}

TEST(XyzHostile, RandomBytesAreRefused) {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 500; ++trial) {
    std::string s(1 + rng() % 512, '\0');
    for (auto& c : s) c = static_cast<char>(rng());
    EXPECT_THROW(read_text(s, "random.xyz"), ReadError);
    // Printable random text: numbers only by rare chance, never a crash.
    for (auto& c : s) c = static_cast<char>(" \n,;.-+0123456789eEabc#/"[rng() % 24]);
    try {
      const auto r = read_text(s, "printable.xyz");
      EXPECT_LE(r.cloud.size(), s.size() / 6);
    } catch (const ReadError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("printable.xyz: ", 0), 0u) << e.what();
    }
  }
}
