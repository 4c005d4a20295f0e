// Whole scenarios: byte-identical for the same preset and seed; local sections placed
// with their ground truth lie on the map; control points follow the grid transform.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_map>

#include "adit/io/read.hpp"
#include "adit/sim/scenario.hpp"

namespace adit::sim {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::path(ADIT_BINARY_DIR) / "test_sim_tmp" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::map<std::string, std::string> read_tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    files[fs::relative(e.path(), root).string()] = s.str();
  }
  return files;
}

ScenarioConfig small_config() {
  ScenarioConfig c;
  c.preset = "curved_drift";
  c.seed = 42;
  c.mesh.resolution_m = 0.3;
  c.map_voxel_m = 0.3;
  c.sensors = {"vlp16", "zeb_revo"};
  c.lengths_m = {10};
  c.negative_sections = 1;
  c.negative_length_m = 10;
  c.local_voxel_m = 0.1;
  c.gcp_count = 10;
  return c;
}

TEST(Scenario, SamePresetAndSeedGiveIdenticalFiles) {
  ScenarioConfig c = small_config();
  const fs::path a = temp_dir("det_a"), b = temp_dir("det_b");
  c.num_threads = 2;
  generate_scenario(c, a);
  c.num_threads = 1;  // scheduling must not matter either
  generate_scenario(c, b);
  const auto fa = read_tree(a), fb = read_tree(b);
  ASSERT_GT(fa.size(), 10u);
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs";
  }
  // A different seed gives a different mine.
  c.seed = 43;
  const fs::path d = temp_dir("det_c");
  generate_scenario(c, d);
  EXPECT_NE(read_tree(d).at("map/map_mapping.las"), fa.at("map/map_mapping.las"));
}

// Nearest-neighbour distances from `query` (map frame) to the map cloud, via a hash grid.
std::vector<double> nn_distances(const PointCloud& map, const std::vector<Eigen::Vector3d>& query) {
  const double cell = 0.5;
  const auto key = [&](const Eigen::Vector3d& p) {
    const auto q = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cell)); };
    return (q(p.x()) * 73856093) ^ (q(p.y()) * 19349663) ^ (q(p.z()) * 83492791);
  };
  std::unordered_multimap<std::int64_t, Eigen::Vector3d> grid;
  for (const auto& p : map.points) {
    const Eigen::Vector3d a = p.cast<double>();
    grid.emplace(key(a), a);
  }
  std::vector<double> out;
  for (const auto& q : query) {
    double best = 1e9;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto r = grid.equal_range(key(q + cell * Eigen::Vector3d(dx, dy, dz)));
          for (auto it = r.first; it != r.second; ++it)
            best = std::min(best, (it->second - q).norm());
        }
    out.push_back(best);
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1))];
}

void check_scenario(const fs::path& root, double z_span_min) {
  std::ifstream in(root / "manifest.json");
  ASSERT_TRUE(in) << root;
  const auto m = nlohmann::json::parse(in);
  const double voxel = m["map"]["voxel_m"];
  const auto map = io::read_cloud(root / m["map"]["grid"]["cloud"].get<std::string>()).cloud;
  ASSERT_GT(map.size(), 1000u);
  const Eigen::Vector3d origin(m["map_origin"][0], m["map_origin"][1], m["map_origin"][2]);
  PointCloud map_frame = map;
  set_origin(map_frame, origin);
  int positives = 0, negatives = 0;
  for (const auto& s : m["sections"]) {
    Eigen::Matrix4d T;
    for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = s["T_map_scan"][i];
    const auto local = io::read_cloud(root / s["cloud"].get<std::string>()).cloud;
    ASSERT_GT(local.size(), 100u) << s["id"];
    std::vector<Eigen::Vector3d> q;
    for (std::size_t i = 0; i < local.size(); i += 7) {
      if (local.has_classification() && local.classification[i] != std::uint8_t(PointLabel::rock))
        continue;
      q.push_back((T * local.absolute(i).homogeneous()).head<3>());
    }
    const auto d = nn_distances(map_frame, q);
    if (s["in_map"]) {
      // Noise (2 cm) plus map spacing (half a voxel diagonal) plus grid scale over 30 m.
      EXPECT_LT(quantile(d, 0.5), 0.5 * voxel + 0.03) << s["id"];
      EXPECT_LT(quantile(d, 0.9), 0.87 * voxel + 0.06) << s["id"];
      ++positives;
    } else {
      EXPECT_GT(quantile(d, 0.1), 5.0) << s["id"] << " lies on the map but should not";
      ++negatives;
    }
  }
  EXPECT_GT(positives, 0);
  EXPECT_GT(negatives, 0);
  // Control points: grid side = transform(mapping side) within the survey noise.
  Eigen::Matrix4d G;
  for (int i = 0; i < 16; ++i) G(i / 4, i % 4) = m["mapping_to_grid"]["matrix"][i];
  std::ifstream g(root / "gcp.csv");
  std::string line;
  std::getline(g, line);
  EXPECT_EQ(line, "id,x,y,z,E,N,H");
  int n = 0;
  double zmin = 1e9, zmax = -1e9;
  const double sigma = m["control_points"]["survey_sigma_m"];
  while (std::getline(g, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    std::string id;
    Eigen::Vector3d x, e;
    ss >> id >> x.x() >> x.y() >> x.z() >> e.x() >> e.y() >> e.z();
    const Eigen::Vector3d pred = (G * x.homogeneous()).head<3>();
    EXPECT_LT((pred - e).cwiseAbs().maxCoeff(), 5 * sigma + 1e-3) << id;
    zmin = std::min(zmin, x.z());
    zmax = std::max(zmax, x.z());
    ++n;
  }
  EXPECT_GE(n, 10);
  EXPECT_GE(zmax - zmin, z_span_min);
  // The grid has realistic magnitudes and a scale that differs from 1.
  EXPECT_GT(G(0, 3), 1e5);
  EXPECT_GT(G(1, 3), 1e6);
  const double scale = m["mapping_to_grid"]["scale"];
  EXPECT_GT(std::abs(scale - 1.0), 1e-4);
}

TEST(Scenario, SectionsLieOnTheMapWithTheirGroundTruth) {
  const fs::path root = temp_dir("gt");
  ScenarioConfig c = small_config();
  c.raw_frames = "none";
  const auto s = generate_scenario(c, root);
  EXPECT_EQ(s.sections, 3u);
  check_scenario(root, 0.0);
}

TEST(Scenario, CommittedDemoIsConsistent) {
  const fs::path root = fs::path(ADIT_SOURCE_DIR) / "maps" / "demo";
  ASSERT_TRUE(fs::exists(root / "manifest.json")) << "remake it: see maps/README.md";
  check_scenario(root, 15.0);  // both levels, ~20 m apart
}

// A map that predates new excavation: the map stops at each heading's old face (which it
// holds), the mapping trajectory never passes it, and every section reaches past it.
TEST(Scenario, MapPredatingExcavationStopsAtTheOldFace) {
  ScenarioConfig c = small_config();
  c.preset = "regular_drift";
  c.sensors = {"vlp16", "zeb_revo"};
  c.lengths_m = {20};
  c.negative_sections = 0;
  c.raw_frames = "none";
  c.excavation_m = 10;
  const fs::path root = temp_dir("excavated");
  generate_scenario(c, root);
  std::ifstream in(root / "manifest.json");
  const auto m = nlohmann::json::parse(in);
  const auto& headings = m["map"]["predates_excavation"]["headings"];
  ASSERT_GE(headings.size(), 1u);
  const Eigen::Vector3d origin(m["map_origin"][0], m["map_origin"][1], m["map_origin"][2]);
  PointCloud map = io::read_cloud(root / "map" / "map_grid.las").cloud;
  set_origin(map, origin);
  // (along the axis past the face, distance from the drift's axis line), map frame.
  const auto place = [&](const nlohmann::json& h, const Eigen::Vector3d& p) {
    const Eigen::Vector3d f(h["old_face_map"][0], h["old_face_map"][1], h["old_face_map"][2]);
    const Eigen::Vector3d a(h["axis_map"][0], h["axis_map"][1], h["axis_map"][2]);
    const Eigen::Vector3d r = p - f;
    const double along = r.dot(a);
    const Eigen::Vector3d side = r - along * a;
    return std::pair{along, std::hypot(side.x(), side.y())};
  };
  for (const auto& h : headings) {
    int beyond = 0, face = 0;
    for (std::size_t i = 0; i < map.size(); ++i) {
      const auto [along, lateral] = place(h, map.points[i].cast<double>());
      if (lateral > 2.0) continue;
      beyond += along > 0.6 && along < 12.0;
      face += std::abs(along) < 0.4;
    }
    EXPECT_EQ(beyond, 0) << h["drift"];
    EXPECT_GT(face, 20) << h["drift"];
    std::ifstream t(root / "map" / "trajectory_grid.tum");
    std::string line;
    int passed = 0;
    while (std::getline(t, line)) {
      std::istringstream ss(line);
      double time;
      Eigen::Vector3d p;
      ss >> time >> p.x() >> p.y() >> p.z();
      const auto [along, lateral] = place(h, p - origin);
      passed += along > 0.6 && lateral < 3.0;
    }
    EXPECT_EQ(passed, 0) << "the mapping run drove through rock not yet dug";
  }
  int sections = 0;
  for (const auto& s : m["sections"]) {
    if (!s["in_map"]) continue;
    Eigen::Matrix4d T;
    for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = s["T_map_scan"][i];
    const auto local = io::read_cloud(root / s["cloud"].get<std::string>()).cloud;
    double reach = -1e9;
    for (std::size_t i = 0; i < local.size(); ++i) {
      const Eigen::Vector3d p = (T * local.absolute(i).homogeneous()).head<3>();
      for (const auto& h : headings) {
        const auto [along, lateral] = place(h, p);
        if (lateral < 2.0) reach = std::max(reach, along);
      }
    }
    EXPECT_GT(reach, 3.0) << s["id"] << " does not reach past the old face";
    ++sections;
  }
  EXPECT_EQ(sections, 2);
  c.excavation_m = 200;  // longer than any heading
  EXPECT_THROW(generate_scenario(c, temp_dir("excavated_bad")), std::invalid_argument);
}

TEST(Scenario, BadConfigIsRefusedByName) {
  ScenarioConfig c = small_config();
  c.preset = "nowhere";
  EXPECT_THROW(generate_scenario(c, temp_dir("bad")), std::invalid_argument);
  c = small_config();
  c.sensors = {"kinect"};
  try {
    generate_scenario(c, temp_dir("bad"));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kinect"), std::string::npos);
  }
  c = small_config();
  c.map_voxel_m = 0;
  EXPECT_THROW(generate_scenario(c, temp_dir("bad")), std::invalid_argument);
}

}  // namespace
}  // namespace adit::sim
