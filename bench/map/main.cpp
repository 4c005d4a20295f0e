// bench_map: pack and load times of a map package.
//
//   bench_map [--cloud FILE --crs CRS [--trajectory TUM]] [--voxel M] [--feature-trees N]
//             [--out FILE.json]
//
// Without --cloud it packs a synthetic drift network in EPSG:5186 sized to give about
// 1e5 points after 0.5 m voxels (5 parallel 200 m drifts of 2.5 m radius joined by two
// cross-cuts, sampled every 0.2 m, with a mapping trajectory along every drift). With
// --cloud it packs that cloud (e.g. the simulator's demo map, in grid coordinates).
// Prints JSON (and writes it to --out): build time per stage, write time, load time with
// indices (point kd-tree, FPFH index restored from the package, octree) and without, the
// same load when the FPFH index has to be built instead, file size. Targets (issue 5):
// pack <= 30 s, load <= 0.5 s on 2 cores for ~1e5 points.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "adit/io/read.hpp"
#include "adit/io/tum.hpp"
#include "adit/map/build.hpp"
#include "adit/map/package.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void add_drift(adit::PointCloud& cloud, adit::Trajectory& traj, const Eigen::Vector3f& a,
               const Eigen::Vector3f& b, std::mt19937& rng, double& t) {
  const Eigen::Vector3f axis = (b - a).normalized();
  const Eigen::Vector3f u = axis.unitOrthogonal(), v = axis.cross(u);
  const float len = (b - a).norm();
  std::normal_distribution<float> noise(0.f, 0.01f);
  for (float s = 0.f; s < len; s += 0.2f) {
    for (float ang = 0.f; ang < 2.f * float(M_PI); ang += 0.08f) {
      const float r = 2.5f + 0.15f * std::sin(3.f * ang + 0.37f * s) * std::cos(0.11f * s);
      const Eigen::Vector3f p = a + s * axis + r * (std::cos(ang) * u + std::sin(ang) * v);
      cloud.points.push_back(p + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
    }
  }
  for (float s = 0.f; s <= len; s += 1.f) {
    adit::TimedPose3 pose;
    pose.t = t += 0.1;
    pose.T.translation() = cloud.origin + (a + s * axis).cast<double>();
    traj.poses.push_back(pose);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string cloud_file, traj_file, crs = "EPSG:5186", out_file;
  float voxel = 0.5f;
  int feature_trees = 4;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--cloud")
      cloud_file = v;
    else if (k == "--trajectory")
      traj_file = v;
    else if (k == "--crs")
      crs = v;
    else if (k == "--voxel")
      voxel = std::stof(v);
    else if (k == "--feature-trees")
      feature_trees = std::stoi(v);
    else if (k == "--out")
      out_file = v;
    else {
      std::cerr << "bench_map: unknown option " << k << '\n';
      return 2;
    }
  }
  adit::PointCloud cloud;
  adit::Trajectory traj;
  std::string input = "synthetic drift network";
  if (cloud_file.empty()) {
    cloud.origin = {234000.0, 456000.0, -300.0};
    std::mt19937 rng(1);
    double t = 0.0;
    for (int k = 0; k < 5; ++k)
      add_drift(cloud, traj, {0.f, 25.f * k, 0.f}, {200.f, 25.f * k, 0.f}, rng, t);
    add_drift(cloud, traj, {50.f, -5.f, 0.f}, {50.f, 105.f, 0.f}, rng, t);
    add_drift(cloud, traj, {150.f, -5.f, 0.f}, {150.f, 105.f, 0.f}, rng, t);
  } else {
    cloud = adit::io::read_cloud(cloud_file).cloud;
    if (!traj_file.empty()) traj = adit::io::read_tum(traj_file);
    input = cloud_file;
  }
  adit::map::BuildConfig config;
  config.downsample.voxel_size = voxel;
  auto t0 = Clock::now();
  adit::map::BuildStats stats;
  adit::map::MapContents contents = adit::map::build_map(cloud, traj, crs, config, {}, &stats);
  contents.feature_index->trees = feature_trees;
  const double build_s = since(t0);
  const auto path = std::filesystem::temp_directory_path() / "adit_bench_map.adm";
  t0 = Clock::now();
  adit::map::write_package(path, contents);
  const double write_s = since(t0);
  // Load with everything (as the server does), then bare (map + checksums only).
  double load_s = 1e9, bare_s = 1e9, point_s = 1e9, feature_s = 1e9, octree_s = 1e9;
  double rebuild_s = 1e9;
  std::size_t loaded = 0;
  std::string source;
  for (int rep = 0; rep < 3; ++rep) {
    t0 = Clock::now();
    adit::map::LoadOptions full;
    full.feature_index.trees = feature_trees;
    const adit::map::MapPackage m(path, full);
    load_s = std::min(load_s, since(t0));
    loaded = m.size();
    source = m.feature_index_source() == adit::map::IndexSource::restored ? "restored" : "built";
    // The same load when the stored index does not fit the loader's config: built at load.
    adit::map::LoadOptions other = full;
    other.feature_index.trees = feature_trees + 1;
    t0 = Clock::now();
    const adit::map::MapPackage r(path, other);
    rebuild_s = std::min(rebuild_s, since(t0));
    adit::map::LoadOptions bare;
    bare.build_point_index = bare.build_feature_index = bare.load_occupancy = false;
    t0 = Clock::now();
    const adit::map::MapPackage b(path, bare);
    bare_s = std::min(bare_s, since(t0));
    // Each index alone, to see where load time goes.
    for (int which = 0; which < 3; ++which) {
      adit::map::LoadOptions one = bare;
      one.feature_index.trees = feature_trees;
      (which == 0   ? one.build_point_index
       : which == 1 ? one.build_feature_index
                    : one.load_occupancy) = true;
      t0 = Clock::now();
      const adit::map::MapPackage x(path, one);
      double& slot = which == 0 ? point_s : which == 1 ? feature_s : octree_s;
      slot = std::min(slot, since(t0) - bare_s);
    }
  }
  const nlohmann::json j{
      {"input", input},
      {"input_points", stats.input_points},
      {"map_points", loaded},
      {"trajectory_poses", traj.size()},
      {"voxel_m", stats.cell_size},
      {"file_bytes", std::filesystem::file_size(path)},
      {"pack_seconds", build_s + write_s},
      {"build_seconds",
       {{"total", build_s},
        {"downsample", stats.seconds_downsample},
        {"normals", stats.seconds_normals},
        {"fpfh", stats.seconds_fpfh},
        {"occupancy", stats.seconds_occupancy}}},
      {"write_seconds", write_s},
      {"load_seconds", load_s},
      {"feature_index_trees", feature_trees},
      {"feature_index_source", source},
      {"load_seconds_building_feature_index", rebuild_s},
      {"load_seconds_without_indices", bare_s},
      {"load_seconds_extra",
       {{"point_index", point_s}, {"feature_index", feature_s}, {"octree", octree_s}}},
      {"targets", {{"pack_seconds", 30.0}, {"load_seconds", 0.5}}}};
  std::cout << j.dump(2) << '\n';
  if (!out_file.empty()) std::ofstream(out_file) << j.dump(2) << '\n';
  std::filesystem::remove(path);
  return 0;
}
