// adit-bench-map-variant --manifest M --out DIR [--map-voxel V] [--bend-m B] [--seed N]
//
// A variant of a simulated scenario's map for the sweep: its grid map thinned to one point
// per V-metre voxel (another map spacing), and optionally bent as a SLAM map without loop
// closure bends: yawed about the map's centre by an angle growing with the distance along
// the map's longest horizontal axis, and sagging with it, so that points 100 m from the
// centre move B metres sideways and B/2 down. The mapping trajectory bends with the map.
// Writes DIR/map_grid.las, DIR/trajectory_grid.tum and DIR/manifest.json: the manifest with
// absolute section paths and every T_map_scan moved by the bend's local rigid part at the
// section (the simulator's own truth for the bent map, not a registration result).
#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../common/pose_json.hpp"
#include "adit/io/read.hpp"
#include "adit/io/tum.hpp"
#include "adit/io/write.hpp"
#include "adit/registration/downsample.hpp"

namespace fs = std::filesystem;
using adit::bench::matrix_pose;
using adit::bench::pose_json;
using nlohmann::json;

namespace {

// The bend in the map frame (grid minus map_origin): p -> f(p).
struct Bend {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();
  double kappa = 0;  ///< yaw per metre along the axis (rad/m); sideways offset kappa s^2
  double sag = 0;    ///< downward offset per square metre along the axis
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d d = p.head<2>() - centre;
    const double s = d.dot(axis);
    const Eigen::Vector2d r = Eigen::Rotation2Dd(kappa * s) * d;
    return {centre.x() + r.x(), centre.y() + r.y(), p.z() - sag * s * s};
  }
  // The rigid motion nearest to the bend around q: rotation from the Jacobian's polar part.
  Eigen::Isometry3d local(const Eigen::Vector3d& q) const {
    Eigen::Matrix3d J;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d h = 1e-3 * Eigen::Vector3d::Unit(a);
      J.col(a) = ((*this)(q + h) - (*this)(q - h)) / 2e-3;
    }
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = svd.matrixU() * svd.matrixV().transpose();
    T.translation() = (*this)(q)-T.linear() * q;
    return T;
  }
};

// Centre and longest horizontal axis (principal direction) of the map, map frame.
Bend bend_for(const adit::PointCloud& map, const Eigen::Vector3d& map_origin, double bend_m) {
  Bend b;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < map.size(); ++i) mean += (map.absolute(i) - map_origin).head<2>();
  mean /= static_cast<double>(map.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector2d d = (map.absolute(i) - map_origin).head<2>() - mean;
    C += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
  b.centre = mean;
  b.axis = es.eigenvectors().col(1);
  b.kappa = bend_m / (100.0 * 100.0);  // sideways kappa s^2 = bend_m at s = 100 m
  b.sag = 0.5 * bend_m / (100.0 * 100.0);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A thinned and/or bent variant of a simulated scenario's map, with its truths."};
  std::string manifest_path, out;
  double voxel = 0, bend_m = 0;
  app.add_option("--manifest", manifest_path, "the scenario's manifest.json")->required();
  app.add_option("--out", out, "output folder (created)")->required();
  app.add_option("--map-voxel", voxel, "thin the map to one point per voxel, m (0: as it is)")
      ->check(CLI::Range(0.0, 2.0));
  app.add_option("--bend-m", bend_m, "sideways bend at 100 m from the centre, m (0: none)")
      ->check(CLI::Range(0.0, 20.0));
  CLI11_PARSE(app, argc, argv);
  try {
    const fs::path root = fs::absolute(manifest_path).parent_path();
    json m = json::parse(std::ifstream(manifest_path));
    const Eigen::Vector3d origin(m["map_origin"][0].get<double>(), m["map_origin"][1].get<double>(),
                                 m["map_origin"][2].get<double>());
    adit::PointCloud map =
        adit::io::read_cloud(root / m["map"]["grid"]["cloud"].get<std::string>()).cloud;
    adit::Trajectory traj =
        adit::io::read_tum(root / m["map"]["grid"]["trajectory"].get<std::string>());
    if (voxel > 0) {
      adit::registration::DownsampleConfig dc;
      dc.voxel_size = static_cast<float>(voxel);
      dc.isolated.enabled = false;
      const auto ds = adit::registration::downsample(map.points, dc);
      adit::PointCloud thin;
      thin.origin = map.origin;
      thin.crs = map.crs;
      thin.points = ds.points;
      map = std::move(thin);
    }
    const Bend bend = bend_for(map, origin, bend_m);
    if (bend_m > 0) {
      for (std::size_t i = 0; i < map.size(); ++i)
        map.points[i] = (bend(map.absolute(i) - origin) + origin - map.origin).cast<float>();
      for (auto& p : traj.poses) {
        const Eigen::Isometry3d T_map = Eigen::Translation3d(-origin) * p.T;
        p.T = Eigen::Translation3d(origin) * bend.local(T_map.translation()) * T_map;
      }
    }
    fs::create_directories(out);
    adit::io::write_cloud(fs::path(out) / "map_grid.las", map);
    adit::io::write_tum(fs::path(out) / "trajectory_grid.tum", traj);
    for (auto& s : m["sections"]) {
      for (const char* k : {"cloud", "trajectory"})
        if (s.contains(k) && s[k].is_string()) s[k] = (root / s[k].get<std::string>()).string();
      if (bend_m <= 0 || !s.value("in_map", true)) continue;
      const Eigen::Isometry3d T = matrix_pose(s["T_map_scan"]);
      const adit::PointCloud cloud = adit::io::read_cloud(s["cloud"].get<std::string>()).cloud;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();  // the section's centre, map frame
      for (std::size_t i = 0; i < cloud.size(); ++i) c += T * cloud.absolute(i);
      c /= static_cast<double>(std::max<std::size_t>(1, cloud.size()));
      s["T_map_scan"] = pose_json(bend.local(c) * T);
      s["bend_shift_m"] = (bend(c) - c).norm();
    }
    m["map"]["grid"]["cloud"] = (fs::absolute(out) / "map_grid.las").string();
    m["map"]["grid"]["trajectory"] = (fs::absolute(out) / "trajectory_grid.tum").string();
    m["variant"] = {{"source", fs::absolute(manifest_path).string()},
                    {"map_voxel_m", voxel},
                    {"bend_m_at_100m", bend_m},
                    {"map_points", map.size()}};
    std::ofstream(fs::path(out) / "manifest.json") << m.dump(1) << '\n';
    std::cerr << "map variant: " << map.size() << " points, voxel " << voxel << " m, bend "
              << bend_m << " m at 100 m -> " << out << '\n';
  } catch (const std::exception& e) {
    std::cerr << "adit-bench-map-variant: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
