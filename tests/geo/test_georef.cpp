// Georeferencing from ground control points: synthetic surveys with a known similarity.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "adit/geo/control_points.hpp"
#include "adit/geo/georef.hpp"

namespace {

using namespace adit::geo;

constexpr double kNoise = 0.01;  // m, 1-sigma per axis of the simulated survey

struct Scenario {
  Crs crs = Crs::parse("utm:52N");
  Similarity truth;
  Eigen::Vector3d extent_min{-600, -400, -80}, extent_max{600, 400, 80};
  std::vector<ControlPoint> points;
};

// n control points spread over a 1200 x 800 x 160 m mine, surveyed with `noise` (1-sigma
// per axis); the true map->grid transform has the UTM site's combined scale (about -290 ppm).
Scenario make_scenario(unsigned seed, int n = 12, double sigma = kNoise) {
  Scenario s;
  s.truth.rotation = (Eigen::AngleAxisd(37.0 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(0.2 * M_PI / 180, Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
  s.truth.translation = {570000.25, 4100000.75, -300.0};
  s.truth.scale = s.crs.combined_scale_factor(s.truth.translation);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int i = 0; i < n; ++i) {
    ControlPoint p;
    p.id = "GCP" + std::to_string(i + 1);
    for (int a = 0; a < 3; ++a)
      p.map[a] = s.extent_min[a] + (s.extent_max[a] - s.extent_min[a]) * u(rng);
    p.grid = s.truth(p.map) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    s.points.push_back(p);
  }
  return s;
}

// Largest error of the fitted transform over the extent's corners and 1000 random points.
double worst_extent_error(const Scenario& s, const Similarity& fit) {
  double worst = 0.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 1008; ++i) {
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      const double t = i < 8 ? ((i >> a) & 1) : u(rng);
      p[a] = s.extent_min[a] + (s.extent_max[a] - s.extent_min[a]) * t;
    }
    worst = std::max(worst, (fit(p) - s.truth(p)).norm());
  }
  return worst;
}

TEST(Georef, SimilarityRecoversTheTruth) {
  // 16 points with 1 cm noise over 1.2 km: the scale's standard error is about 6 ppm.
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const Scenario s = make_scenario(seed, 16);
    ASSERT_NEAR((s.truth.scale - 1) * 1e6, -290.0, 30.0);  // really exercises the scale
    const GeorefResult r = fit_georef(s.points, s.crs);
    EXPECT_EQ(r.outliers, 0);
    EXPECT_EQ(r.fitted_points, 16);
    EXPECT_LT(worst_extent_error(s, r.T_grid_map), 2.5 * kNoise) << "seed " << seed;
    EXPECT_NEAR(r.T_grid_map.scale, s.truth.scale, 20e-6) << "seed " << seed;
    EXPECT_NEAR(r.rms_fit, kNoise * std::sqrt(3.0), 0.6 * kNoise * std::sqrt(3.0));
    EXPECT_GT(r.rms_leave_one_out, r.rms_fit);  // held-out residuals are larger
    for (const auto& p : r.points) {
      ASSERT_TRUE(p.leave_one_out.has_value());
      EXPECT_NEAR(p.residual.norm3d, p.residual.enh.norm(), 1e-12);
    }
  }
}

TEST(Georef, TwoCentimetreSurveyStaysWithinTheExtentBound) {
  for (unsigned seed : {5u, 6u, 7u}) {
    const Scenario s = make_scenario(seed, 12, 0.02);
    const GeorefResult r = fit_georef(s.points, s.crs);
    EXPECT_EQ(r.outliers, 0) << "seed " << seed;
    EXPECT_LT(worst_extent_error(s, r.T_grid_map), 2.5 * 0.02) << "seed " << seed;
  }
}

TEST(Georef, ScaledRigidUsesTheSiteFactor) {
  const Scenario s = make_scenario(11);
  GeorefConfig c;
  c.model = GeorefModel::scaled_rigid;
  const GeorefResult r = fit_georef(s.points, s.crs, c);
  EXPECT_DOUBLE_EQ(r.T_grid_map.scale, r.site_combined_factor);
  EXPECT_NEAR(r.site_combined_factor, r.site_point_scale * r.site_elevation_factor, 1e-15);
  EXPECT_NEAR(r.T_grid_map.scale, s.truth.scale, 1e-6);
  EXPECT_LT(worst_extent_error(s, r.T_grid_map), 2.5 * kNoise);
  EXPECT_GT(r.site_elevation_factor, 1.0);  // below the ellipsoid
}

TEST(Georef, RigidShowsTheMissingScale) {
  const Scenario s = make_scenario(12);
  GeorefConfig c;
  c.model = GeorefModel::rigid;
  c.exclude_outliers = false;
  const GeorefResult r = fit_georef(s.points, s.crs, c);
  EXPECT_EQ(r.T_grid_map.scale, 1.0);
  // -290 ppm over +-400 m leaves residuals of several centimetres.
  EXPECT_GT(r.rms_fit, 0.05);
}

TEST(Georef, DisplacedPointIsFlaggedAndLeftOut) {
  Scenario s = make_scenario(21, 14);
  s.points[5].grid.x() += 0.5;
  const GeorefResult r = fit_georef(s.points, s.crs);
  EXPECT_EQ(r.outliers, 1);
  ASSERT_TRUE(r.points[5].outlier);
  for (std::size_t i = 0; i < r.points.size(); ++i)
    if (i != 5) {
      EXPECT_FALSE(r.points[i].outlier) << r.points[i].id;
    }
  EXPECT_NEAR(r.points[5].residual.enh.x(), 0.5, 4 * kNoise);
  EXPECT_EQ(r.fitted_points, 13);
  EXPECT_LT(worst_extent_error(s, r.T_grid_map), 2.5 * kNoise);
}

TEST(Georef, OutlierStillFlaggedWhenKeptInTheFit) {
  Scenario s = make_scenario(22, 12);
  s.points[2].grid.y() -= 0.5;
  GeorefConfig c;
  c.exclude_outliers = false;
  const GeorefResult r = fit_georef(s.points, s.crs, c);
  EXPECT_TRUE(r.points[2].outlier);
  EXPECT_EQ(r.outliers, 1);
  EXPECT_EQ(r.fitted_points, 12);
}

TEST(Georef, CheckPointsAreHeldOut) {
  Scenario s = make_scenario(31, 14);
  s.points[0].check = s.points[7].check = true;
  s.points[7].grid.z() += 0.3;  // a bad check point says so, and does not move the fit
  const GeorefResult r = fit_georef(s.points, s.crs);
  EXPECT_EQ(r.check_points, 2);
  EXPECT_EQ(r.fitted_points, 12);
  EXPECT_LT(r.points[0].residual.norm3d, 4 * kNoise);
  EXPECT_NEAR(r.points[7].residual.enh.z(), 0.3, 4 * kNoise);
  EXPECT_FALSE(r.points[7].outlier);
  EXPECT_GT(r.rms_check, 0.15);
  EXPECT_LT(worst_extent_error(s, r.T_grid_map), 2.5 * kNoise);
}

std::string message_of(const std::vector<ControlPoint>& pts, const Crs& crs) {
  try {
    fit_georef(pts, crs);
  } catch (const GeorefError& e) {
    return e.what();
  }
  return "";
}

TEST(Georef, RefusesTooFewPoints) {
  Scenario s = make_scenario(41, 4);
  s.points[3].check = true;
  s.points.erase(s.points.begin());
  EXPECT_NE(message_of(s.points, s.crs).find("at least 3"), std::string::npos);
}

TEST(Georef, RefusesCollinearPoints) {
  Scenario s = make_scenario(42, 8);
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    s.points[i].map = Eigen::Vector3d(50.0 * i, 10.0 * i, 0.0);
    s.points[i].grid = s.truth(s.points[i].map);
  }
  EXPECT_NE(message_of(s.points, s.crs).find("collinear"), std::string::npos);
}

TEST(Georef, RefusesDuplicateIds) {
  Scenario s = make_scenario(43, 6);
  s.points[4].id = s.points[1].id;
  EXPECT_NE(message_of(s.points, s.crs).find("duplicate"), std::string::npos);
}

TEST(Georef, RefusesWrongUnits) {
  Scenario mm = make_scenario(44);
  for (auto& p : mm.points) p.map *= 1000.0;
  EXPECT_NE(message_of(mm.points, mm.crs).find("millimetres"), std::string::npos);
  Scenario ft = make_scenario(45);
  for (auto& p : ft.points)
    p.grid = ft.truth.translation + (p.grid - ft.truth.translation) / 0.3048;
  EXPECT_NE(message_of(ft.points, ft.crs).find("feet"), std::string::npos);
}

TEST(Georef, RefusesSwappedEastingNorthing) {
  Scenario s = make_scenario(46);
  for (auto& p : s.points) std::swap(p.grid.x(), p.grid.y());
  EXPECT_NE(message_of(s.points, s.crs).find("swapped"), std::string::npos);
}

TEST(ControlPointCsv, ParsesWithAndWithoutHeader) {
  const auto a = parse_control_points(
      "# survey 2026\nid,x,y,z,E,N,H\nA1,1,2,3,200001.5,600002.25,-310.5\n\n"
      "\"B 2\", 4 ,5,6,200004,600005,-306\r\n",
      "a.csv");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].id, "B 2");
  EXPECT_EQ(a[0].grid, Eigen::Vector3d(200001.5, 600002.25, -310.5));
  EXPECT_EQ(a[1].map, Eigen::Vector3d(4, 5, 6));
  const auto b = parse_control_points("7,1,2,3,4,5,6\n8,1,2,3,4,5,6,1\n", "b.csv");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].id, "7");
  const auto c = parse_control_points("N,E,H,check,id,z,y,x\n1,2,3,yes,P,6,7,8\n", "c.csv");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].grid, Eigen::Vector3d(2, 1, 3));
  EXPECT_EQ(c[0].map, Eigen::Vector3d(8, 7, 6));
  EXPECT_TRUE(c[0].check);
}

TEST(ControlPointCsv, RefusesMalformedText) {
  EXPECT_THROW(parse_control_points("", "e.csv"), GeorefError);
  EXPECT_THROW(parse_control_points("id,x,y,z,E,N\n", "e.csv"), GeorefError);
  EXPECT_THROW(parse_control_points("A,1,2,3,4,5\n", "e.csv"), GeorefError);
  EXPECT_THROW(parse_control_points("A,1,2,x3,4,5,6\n", "e.csv"), GeorefError);
  EXPECT_THROW(parse_control_points("A,1,2,3,4,5,nan\n", "e.csv"), GeorefError);
  EXPECT_THROW(parse_control_points("A,1,2,3,4,5,6\nA,1,2,3,4,5,6\n", "e.csv"), GeorefError);
  EXPECT_THROW(parse_control_points("id,x,y,z,E,N,H,check\nA,1,2,3,4,5,6,maybe\n", "e.csv"),
               GeorefError);
  // The header puts H in column 11; a row of 8 cells stops short of it (a fuzz finding: the
  // row's width was checked against 7 or 8, not against the header's columns).
  try {
    parse_control_points("q,r,s,t,id,x,y,z,E,N,u,H\nA,1,2,3,4,5,6,7\n", "wide.csv");
    ADD_FAILURE() << "a row narrower than its header was read";
  } catch (const GeorefError& e) {
    EXPECT_NE(std::string(e.what()).find("wide.csv:2: expected 12 columns"), std::string::npos)
        << e.what();
  }
  try {
    parse_control_points("A,1,2,3,4,5,6\nA,1,2,3,4,5,6\n", "dup.csv");
  } catch (const GeorefError& e) {
    EXPECT_NE(std::string(e.what()).find("dup.csv:2"), std::string::npos) << e.what();
  }
}

}  // namespace
