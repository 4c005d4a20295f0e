// Zones: GeoJSON and CSV parsing, point-in-zone.

#include <gtest/gtest.h>

#include "adit/map/zones.hpp"

namespace {

using namespace adit::map;

constexpr const char* kGeoJson = R"({
  "type": "FeatureCollection",
  "features": [
    {"type": "Feature", "properties": {"name": "L310", "zmin": -320, "zmax": -300},
     "geometry": {"type": "Polygon", "coordinates": [
       [[100, 100], [200, 100], [200, 200], [100, 200], [100, 100]],
       [[140, 140], [160, 140], [160, 160], [140, 160], [140, 140]]]}},
    {"type": "Feature", "properties": {"name": "ramp"},
     "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [50, 0], [0, 50]]]}}
  ]})";

TEST(Zones, GeoJsonPolygonsWithHolesAndHeights) {
  const auto zones = parse_zones(kGeoJson, "zones.geojson");
  ASSERT_EQ(zones.size(), 2u);
  const Zone& z = zones[0];
  EXPECT_EQ(z.name, "L310");
  EXPECT_EQ(z.outline.size(), 4u);  // closing vertex dropped
  ASSERT_EQ(z.holes.size(), 1u);
  EXPECT_TRUE(contains(z, {120, 120, -310}));
  EXPECT_FALSE(contains(z, {150, 150, -310}));  // in the hole
  EXPECT_FALSE(contains(z, {120, 120, -299}));  // above
  EXPECT_FALSE(contains(z, {120, 120, -321}));  // below
  EXPECT_FALSE(contains(z, {99, 120, -310}));
  EXPECT_FALSE(contains(z, {250, 150, -310}));
  // No height range: unbounded.
  EXPECT_TRUE(contains(zones[1], {10, 10, -5000}));
  EXPECT_FALSE(contains(zones[1], {40, 40, 0}));  // beyond the hypotenuse
}

TEST(Zones, CsvVerticesGroupedByName) {
  const auto zones = parse_zones(
      "name,E,N,zmin,zmax\n# level 1\nA,0,0,-10,0\nA,10,0,-10,0\nA,10,10,-10,0\n"
      "B,20,0,,\nB,30,0,,\nB,30,10,,\nB,20,10,,\n",
      "zones.csv");
  ASSERT_EQ(zones.size(), 2u);
  EXPECT_TRUE(contains(zones[0], {8, 2, -5}));
  EXPECT_FALSE(contains(zones[0], {2, 8, -5}));
  EXPECT_TRUE(contains(zones[1], {25, 5, 1e6}));
}

TEST(Zones, RefusesBadInput) {
  EXPECT_THROW(parse_zones("", "z"), ZoneError);
  EXPECT_THROW(parse_zones("{\"type\": \"FeatureCollection\"", "z"), ZoneError);
  EXPECT_THROW(
      parse_zones(
          R"({"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[0,1]]]}})",
          "z"),
      ZoneError);  // no name
  EXPECT_THROW(
      parse_zones(
          R"({"type":"Feature","properties":{"name":"x"},"geometry":{"type":"Point","coordinates":[0,0]}})",
          "z"),
      ZoneError);
  EXPECT_THROW(
      parse_zones(
          R"({"type":"Feature","properties":{"name":"x","zmin":5,"zmax":1},"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[0,1]]]}})",
          "z"),
      ZoneError);
  EXPECT_THROW(parse_zones("A,0,0,,\nA,1,0,,\n", "z"), ZoneError);  // 2 vertices
  EXPECT_THROW(parse_zones("A,0,0,,\nA,1,0,,\nA,1,1,,\nB,0,0,,\nB,1,0,,\nB,1,1,,\nA,5,5,,\n", "z"),
               ZoneError);  // A resumes
  EXPECT_THROW(parse_zones("A,0,0,1,2\nA,1,0,1,3\nA,1,1,1,2\n", "z"), ZoneError);
  EXPECT_THROW(parse_zones("A,0,zero,,\n", "z"), ZoneError);
  try {
    parse_zones("A,0,0,,\nA,1,0,,\nA,1,1,,\nA,7\n", "bad.csv");
    FAIL();
  } catch (const ZoneError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:4"), std::string::npos) << e.what();
  }
}

}  // namespace
