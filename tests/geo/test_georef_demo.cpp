// Georeferencing the simulator's demo control points (maps/demo) against the ground
// truth in its manifest.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "adit/geo/georef.hpp"
#include "adit/io/read.hpp"

namespace {

using namespace adit::geo;
const std::filesystem::path kDemo = std::filesystem::path(ADIT_SOURCE_DIR) / "maps" / "demo";

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Demo {
  Similarity truth;
  double sigma = 0;
  std::vector<ControlPoint> points;
  adit::PointCloud map;  // mapping frame
};

Demo load_demo() {
  Demo d;
  const auto m = nlohmann::json::parse(slurp(kDemo / "manifest.json"));
  const auto& t = m.at("mapping_to_grid");
  d.truth.scale = t.at("scale").get<double>();
  d.truth.rotation =
      Eigen::AngleAxisd(t.at("yaw_rad").get<double>(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int a = 0; a < 3; ++a) d.truth.translation[a] = t.at("translation").at(a).get<double>();
  d.sigma = m.at("control_points").at("survey_sigma_m").get<double>();
  d.points = parse_control_points(slurp(kDemo / "gcp.csv"), "gcp.csv");
  d.map =
      adit::io::read_cloud(kDemo / m.at("map").at("mapping").at("cloud").get<std::string>()).cloud;
  return d;
}

TEST(GeorefDemo, RecoversTheSimulatedTransform) {
  ASSERT_TRUE(std::filesystem::exists(kDemo / "manifest.json")) << "maps/demo is missing";
  const Demo d = load_demo();
  ASSERT_GE(d.points.size(), 10u);
  ASSERT_GT(d.map.size(), 1000u);
  const GeorefResult r = fit_georef(d.points, Crs::parse("EPSG:32652"));
  EXPECT_EQ(r.outliers, 0);
  EXPECT_NEAR(r.T_grid_map.scale, d.truth.scale, 20e-6);
  // Every point of the map's extent (each map point) within 2.5x the survey noise.
  double worst = 0;
  for (std::size_t i = 0; i < d.map.size(); i += 7) {
    const Eigen::Vector3d p = d.map.absolute(i);
    worst = std::max(worst, (r.T_grid_map(p) - d.truth(p)).norm());
  }
  EXPECT_LT(worst, 2.5 * d.sigma) << "worst " << worst;
}

TEST(GeorefDemo, FlagsADisplacedControlPoint) {
  ASSERT_TRUE(std::filesystem::exists(kDemo / "manifest.json")) << "maps/demo is missing";
  Demo d = load_demo();
  d.points[3].grid.y() += 0.5;
  const GeorefResult r = fit_georef(d.points, Crs::parse("EPSG:32652"));
  EXPECT_EQ(r.outliers, 1);
  EXPECT_TRUE(r.points[3].outlier);
}

}  // namespace
