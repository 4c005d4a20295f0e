#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "adit/io/format.hpp"

using adit::io::detect_format;
using adit::io::Format;
using adit::io::parse_format;

namespace {
std::optional<Format> detect(const std::string& s) {
  return detect_format(std::as_bytes(std::span(s.data(), s.size())));
}
}  // namespace

TEST(Format, DetectsFromFirstBytes) {
  EXPECT_EQ(detect("ply\nformat ascii 1.0\n"), Format::ply);
  EXPECT_EQ(detect("ply\r\nformat ascii 1.0\r\n"), Format::ply);
  EXPECT_EQ(detect("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"), Format::pcd);
  EXPECT_EQ(detect("VERSION .7\nFIELDS x y z\n"), Format::pcd);
  EXPECT_EQ(detect("ASTM-E57\0\0\0\0"), Format::e57);
  EXPECT_EQ(detect("x,y,z\n1,2,3\n"), Format::xyz);
  EXPECT_EQ(detect("1.0 2.0 3.0\n"), Format::xyz);
  EXPECT_EQ(detect(std::string("\x01\x02\xff\xfe garbage", 13)), std::nullopt);
  EXPECT_EQ(detect(""), std::nullopt);
}

TEST(Format, TellsLazFromLasByPointFormatBits) {
  std::string las(227, '\0');
  std::memcpy(las.data(), "LASF", 4);
  las[104] = 6;
  EXPECT_EQ(detect(las), Format::las);
  las[104] = static_cast<char>(6 | 0x80);
  EXPECT_EQ(detect(las), Format::laz);
}

TEST(Format, ParsesCallerNames) {
  EXPECT_EQ(parse_format("PCD"), Format::pcd);
  EXPECT_EQ(parse_format(".ply"), Format::ply);
  EXPECT_EQ(parse_format("csv"), Format::xyz);
  EXPECT_EQ(parse_format("pts"), Format::xyz);
  EXPECT_EQ(parse_format("laz"), Format::laz);
  EXPECT_EQ(parse_format("obj"), std::nullopt);
}
