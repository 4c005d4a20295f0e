// adit::geo::Crs against PROJ (tests/data/crs_reference.csv, made once by
// tests/data/make_crs_reference.sh with cs2cs and proj -V) and against itself.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "adit/geo/crs.hpp"

namespace {

using adit::geo::Crs;
using adit::geo::CrsError;
using adit::geo::Geographic;

struct Reference {
  std::string crs;
  Geographic geo;
  Eigen::Vector3d grid;
  double convergence_deg = 0;
  double point_scale = 0;
};

std::vector<Reference> load_reference() {
  std::ifstream in(std::string(ADIT_SOURCE_DIR) + "/tests/data/crs_reference.csv");
  EXPECT_TRUE(in.good()) << "tests/data/crs_reference.csv missing";
  std::vector<Reference> refs;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    Reference r;
    const std::size_t close = line.find('"', 1);
    r.crs = line.substr(1, close - 1);
    std::stringstream rest(line.substr(close + 2));
    std::vector<double> v;
    std::string cell;
    while (std::getline(rest, cell, ',')) v.push_back(std::stod(cell));
    EXPECT_EQ(v.size(), 8u) << line;
    if (v.size() != 8u) continue;
    r.geo = {v[0], v[1], v[2]};
    r.grid = {v[3], v[4], v[5]};
    r.convergence_deg = v[6];
    r.point_scale = v[7];
    refs.push_back(r);
  }
  return refs;
}

TEST(Crs, MatchesCs2csToOneMillimetre) {
  const auto refs = load_reference();
  ASSERT_GE(refs.size(), 30u);
  for (const auto& r : refs) {
    const Crs crs = Crs::parse(r.crs);
    const Eigen::Vector3d g = crs.to_grid(r.geo);
    EXPECT_NEAR(g.x(), r.grid.x(), 1e-3) << r.crs << " lat " << r.geo.lat_deg;
    EXPECT_NEAR(g.y(), r.grid.y(), 1e-3) << r.crs << " lat " << r.geo.lat_deg;
    EXPECT_NEAR(g.z(), r.grid.z(), 1e-6) << r.crs;
    // Inverse: 1e-8 deg is about 1 mm.
    const Geographic back = crs.to_geographic(r.grid);
    EXPECT_NEAR(back.lat_deg, r.geo.lat_deg, 1e-8) << r.crs;
    EXPECT_NEAR(back.lon_deg, r.geo.lon_deg, 1e-8) << r.crs;
    EXPECT_NEAR(back.height, r.geo.height, 1e-9) << r.crs;
  }
}

TEST(Crs, ConvergenceAndScaleMatchProj) {
  for (const auto& r : load_reference()) {
    const Crs crs = Crs::parse(r.crs);
    // proj -V prints 8 decimals.
    EXPECT_NEAR(crs.convergence_deg(r.grid), r.convergence_deg, 2e-8) << r.crs;
    EXPECT_NEAR(crs.point_scale(r.grid), r.point_scale, 2e-8) << r.crs;
  }
}

TEST(Crs, ConvergenceAndScaleAtKnownPlaces) {
  // On the central meridian: no convergence, scale k0.
  const Crs utm52 = Crs::parse("utm:52N");
  const Eigen::Vector3d cm = utm52.to_grid({37.0, 129.0, 0.0});
  EXPECT_NEAR(cm.x(), 500000.0, 1e-6);
  EXPECT_NEAR(utm52.convergence_deg(cm), 0.0, 1e-12);
  EXPECT_NEAR(utm52.point_scale(cm), 0.9996, 1e-12);
  // UTM scale is 1 about 180 km from the central meridian.
  EXPECT_NEAR(utm52.point_scale({500000.0 + 180000.0, 4100000.0, 0.0}), 1.0, 3e-5);
  // Convergence ~ dlon * sin(lat) near the central meridian (first-order term).
  const Eigen::Vector3d p = utm52.to_grid({37.0, 129.1, 0.0});
  EXPECT_NEAR(utm52.convergence_deg(p), 0.1 * std::sin(37.0 * M_PI / 180.0), 1e-5);
  // Southern hemisphere, east of the central meridian: negative.
  const Crs utm59s = Crs::parse("EPSG:32759");
  EXPECT_LT(utm59s.convergence_deg(utm59s.to_grid({-41.0, 172.0, 0.0})), 0.0);
  // EPSG:5186's origin is its false origin.
  const Crs korea = Crs::parse("EPSG:5186");
  const Eigen::Vector3d o = korea.to_grid({38.0, 127.0, 0.0});
  EXPECT_NEAR(o.x(), 200000.0, 1e-6);
  EXPECT_NEAR(o.y(), 600000.0, 1e-6);
}

TEST(Crs, ElevationAndCombinedFactor) {
  const Crs korea = Crs::parse("EPSG:5186");
  const Eigen::Vector3d at_sea = korea.to_grid({37.0, 127.0, 0.0});
  EXPECT_DOUBLE_EQ(korea.elevation_factor(at_sea), 1.0);
  // 637 m below the ellipsoid on a ~6.37e6 m radius: +100 ppm.
  Eigen::Vector3d deep = at_sea;
  deep.z() = -637.0;
  EXPECT_NEAR(korea.elevation_factor(deep) - 1.0, 100e-6, 1e-6);
  EXPECT_NEAR(korea.combined_scale_factor(deep),
              korea.point_scale(deep) * korea.elevation_factor(deep), 1e-15);
}

TEST(Crs, RoundTripOverTheGrid) {
  std::mt19937 rng(5186);
  for (const char* spec : {"EPSG:5186", "utm:52N", "utm:19S", "EPSG:2193", "EPSG:27700",
                           "tm:lat0=10.5,lon0=-70.25,k=0.9999,x0=1000,y0=-5000,ellps=WGS84"}) {
    const Crs crs = Crs::parse(spec);
    const auto& p = crs.params();
    std::uniform_real_distribution<double> dlat(-5.0, 5.0), dlon(-3.0, 3.0), h(-2000.0, 3000.0);
    for (int i = 0; i < 200; ++i) {
      const double lat0 = p.lat0_deg == 0.0 ? (p.false_northing > 0 ? -30.0 : 30.0) : p.lat0_deg;
      const Geographic g{lat0 + dlat(rng), p.lon0_deg + dlon(rng), h(rng)};
      const Eigen::Vector3d grid = crs.to_grid(g);
      const Eigen::Vector3d again = crs.to_grid(crs.to_geographic(grid));
      EXPECT_LT((again - grid).norm(), 1e-6) << spec;
    }
  }
}

TEST(Crs, ParsesSpellingsAndNames) {
  EXPECT_EQ(Crs::parse("EPSG:5186").name(), "Korea 2000 / Central Belt 2010");
  EXPECT_EQ(Crs::parse("epsg:5186").code(), "EPSG:5186");
  EXPECT_EQ(Crs::parse("EPSG:5181").params().false_northing, 500000.0);
  EXPECT_EQ(Crs::parse("utm:52n").code(), "EPSG:32652");
  EXPECT_EQ(Crs::parse("utm:52N"), Crs::parse("EPSG:32652"));
  EXPECT_EQ(Crs::parse("utm:7S").epsg(), 32707);
  EXPECT_EQ(Crs::parse("EPSG:32759").name(), "WGS 84 / UTM zone 59S");
  const Crs tm = Crs::parse("tm:lat0=38,lon0=127,k=1,x0=200000,y0=600000,ellps=GRS80");
  EXPECT_EQ(tm.epsg(), 0);
  EXPECT_EQ(Crs::parse(tm.code()), tm);  // the code parses back to the same grid
  const Geographic g{37.2, 127.3, 10.0};
  EXPECT_LT((tm.to_grid(g) - Crs::parse("EPSG:5186").to_grid(g)).norm(), 1e-9);
}

TEST(Crs, RefusesBadSpellings) {
  for (const char* bad :
       {"", "EPSG:", "EPSG:4326", "EPSG:32661", "EPSG:32600", "EPSG:12x", "utm:52", "utm:61N",
        "utm:0S", "utm:N", "tm:lat0=38,lon0=127,k=1,x0=0",
        "tm:lat0=38,lon0=127,k=1,x0=0,y0=0,ellps=clarke", "tm:lat0=38,lon0=127,k=0,x0=0,y0=0",
        "tm:lat0=38,lat0=37,lon0=1,k=1,x0=0,y0=0", "tm:lat0=abc,lon0=127,k=1,x0=0,y0=0",
        "tm:lat0=38,lon0=127,k=1,x0=0,y0=0,zone=3", "tm:lat0=95,lon0=127,k=1,x0=0,y0=0",
        "mercator"}) {
    EXPECT_THROW(Crs::parse(bad), CrsError) << bad;
  }
  try {
    Crs::parse("EPSG:4326");
    FAIL();
  } catch (const CrsError& e) {
    EXPECT_NE(std::string(e.what()).find("EPSG:4326"), std::string::npos);
  }
}

}  // namespace
