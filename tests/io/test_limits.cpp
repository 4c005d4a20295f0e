// What a hostile file's header or numbers may make a reader do: allocate only what the data
// holds, and refuse coordinates that no CRS reaches or that lie too far apart for float32
// offsets (coordinate_limits.hpp), naming the point, before the engine fails on them later.

#include <gtest/gtest.h>

#include <string>

#include "adit/io/read.hpp"
#include "adit/io/tum.hpp"

using namespace adit::io;

namespace {

ReadResult read_text(const std::string& s, const std::string& name, Format f) {
  return read_cloud(std::as_bytes(std::span(s.data(), s.size())), name, f);
}

std::string error_of(const std::string& s, const std::string& name, Format f) {
  try {
    read_text(s, name, f);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "";
}

// A PCD header whose extra fields each claim the largest COUNT the reader accepts.
std::string pcd_with_huge_counts(int extra_fields, int points, const std::string& data) {
  std::string fields = "FIELDS x y z", size = "SIZE 4 4 4", type = "TYPE F F F",
              count = "COUNT 1 1 1";
  for (int i = 0; i < extra_fields; ++i) {
    fields += " a" + std::to_string(i);
    size += " 4";
    type += " F";
    count += " 16777216";
  }
  return "VERSION 0.7\n" + fields + "\n" + size + "\n" + type + "\n" + count + "\nWIDTH " +
         std::to_string(points) + "\nPOINTS " + std::to_string(points) + "\nDATA ascii\n" + data;
}

}  // namespace

TEST(ReaderLimits, PcdCountsAllocateOnlyWhatTheDataHolds) {
  // 2000 fields x 2^24 values: 268 TB if sized from the header. No points: an empty cloud.
  const ReadResult r = read_text(pcd_with_huge_counts(2000, 0, ""), "counts.pcd", Format::pcd);
  EXPECT_TRUE(r.cloud.empty());
  // One point whose line holds three values: refused for the values it lacks.
  const std::string e =
      error_of(pcd_with_huge_counts(2000, 1, "1 2 3\n"), "counts.pcd", Format::pcd);
  EXPECT_NE(e.find("counts.pcd"), std::string::npos) << e;
}

TEST(ReaderLimits, CoordinatesNoCrsReachesAreRefused) {
  for (const char* text : {"1e300 0 0\n1 2 3\n", "0 -2e8 0\n", "1 2 1.5e8\n"}) {
    const std::string e = error_of(text, "far.xyz", Format::xyz);
    EXPECT_NE(e.find("no CRS on Earth reaches"), std::string::npos) << text << ": " << e;
  }
  const std::string pcd =
      "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 2\nPOINTS 2\nDATA ascii\n"
      "1e300 0 0\n0 0 0\n";
  EXPECT_NE(error_of(pcd, "far.pcd", Format::pcd).find("no CRS on Earth"), std::string::npos);
}

TEST(ReaderLimits, PointsTooFarFromTheFirstAreRefusedByIndex) {
  const std::string e = error_of("0 0 0\n1 1 1\n600000 0 0\n", "apart.xyz", Format::xyz);
  EXPECT_NE(e.find("point 2 "), std::string::npos) << e;
  EXPECT_NE(e.find("m from the cloud's first point"), std::string::npos) << e;
  // A float that overflows once the first point is subtracted: refused, not infinite.
  EXPECT_FALSE(error_of("1e7 0 0\n-9e7 0 0\n", "apart.xyz", Format::xyz).empty());
}

TEST(ReaderLimits, AMineMapInUtmSpanningKilometresReads) {
  std::string text;
  for (int i = 0; i <= 40; ++i)
    text += std::to_string(500000.0 + i * 1000.0) + " " + std::to_string(4000000.0 - i * 500.0) +
            " " + std::to_string(-800.0 + i) + "\n";
  const ReadResult r = read_text(text, "mine.xyz", Format::xyz);
  ASSERT_EQ(r.cloud.size(), 41u);
  EXPECT_NEAR(r.cloud.absolute(40).x(), 540000.0, 1e-3);
  EXPECT_NEAR(r.cloud.absolute(40).y(), 3980000.0, 1e-3);
}

TEST(ReaderLimits, TrajectoryPositionsNoCrsReachesAreRefused) {
  EXPECT_NO_THROW(parse_tum("0 512000 4100000 -300 0 0 0 1\n", "t.tum"));
  try {
    parse_tum("0 0 0 0 0 0 0 1\n1 1e300 0 0 0 0 0 1\n", "t.tum");
    ADD_FAILURE() << "a position of 1e300 m was accepted";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}
