#pragma once
// Reads a simulator scenario's manifest: sections with their clouds, trajectories and
// ground truth, converted into a map package's frame (the two frames differ only by the
// difference of their double-precision origins).

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace adit::test {

struct SimSection {
  std::string id, sensor;
  bool in_map = true;
  double length_m = 0;
  std::filesystem::path cloud, trajectory;
  Eigen::Isometry3d T_grid_scan = Eigen::Isometry3d::Identity();  ///< translation in grid
};

inline std::vector<SimSection> read_sections(const std::filesystem::path& scenario) {
  std::ifstream in(scenario / "manifest.json");
  const auto m = nlohmann::json::parse(in);
  const Eigen::Vector3d map_origin(m["map_origin"][0].get<double>(),
                                   m["map_origin"][1].get<double>(),
                                   m["map_origin"][2].get<double>());
  std::vector<SimSection> out;
  for (const auto& s : m["sections"]) {
    SimSection x;
    x.id = s["id"];
    x.sensor = s["sensor"];
    x.in_map = s["in_map"];
    x.length_m = s["length_m"];
    x.cloud = scenario / s["cloud"].get<std::string>();
    x.trajectory = scenario / s["trajectory"].get<std::string>();
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = s["T_map_scan"][r * 4 + c].get<double>();
    x.T_grid_scan.matrix() = T;
    x.T_grid_scan.translation() += map_origin;
    out.push_back(x);
  }
  return out;
}

/// Translation (m) and rotation (deg) between an estimate in a package's map frame (with
/// `package_origin`) and the truth in grid coordinates.
inline std::pair<double, double> grid_error(const Eigen::Isometry3d& T_map_scan,
                                            const Eigen::Vector3d& package_origin,
                                            const Eigen::Isometry3d& T_grid_scan) {
  const Eigen::Vector3d t = package_origin + T_map_scan.translation();
  const double dt = (t - T_grid_scan.translation()).norm();
  const double dr =
      Eigen::AngleAxisd(T_map_scan.linear().transpose() * T_grid_scan.linear()).angle() * 180.0 /
      3.14159265358979323846;
  return {dt, dr};
}

}  // namespace adit::test
