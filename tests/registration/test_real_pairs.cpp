// Acceptance on real scans (../shared/data/real): small_gicp and fast_gicp outdoor pairs
// against their reference transforms, by ICP from 1 m / 10 deg off and globally from
// identity; locus_garage's scan lands in its map.
//
// Outdoor parameters (not the mine defaults): spinning-LiDAR scans are sparse at range and
// the scene is open, so features use 0.5 m voxels with 1.5 m normals and 3 m FPFH, ICP
// 0.25 m voxels, and ICP from a far start runs coarse-to-fine (3 m, 1 m, 0.5 m max
// correspondence distance).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "adit/io/read.hpp"
#include "adit/registration/global_registration.hpp"

namespace adit::registration {
namespace {

const std::filesystem::path kData = ADIT_SHARED_DATA;

struct Cloud {
  Points points;
  Eigen::Vector3d origin;
};

Cloud load(const std::filesystem::path& p) {
  io::ReadResult r = io::read_cloud(p);
  return {std::move(r.cloud.points), r.cloud.origin};
}

Eigen::Isometry3d read_matrix(const std::filesystem::path& p) {
  std::ifstream in(p);
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (!(in >> m(i, j))) throw std::runtime_error("cannot read 4x4 matrix from " + p.string());
  Eigen::Isometry3d T;
  T.matrix() = m;
  return T;
}

// A transform between absolute frames, expressed between the clouds' offset frames.
Eigen::Isometry3d to_offsets(const Eigen::Isometry3d& T_abs, const Cloud& source,
                             const Cloud& target) {
  return Eigen::Translation3d(-target.origin) * T_abs * Eigen::Translation3d(source.origin);
}

std::pair<double, double> pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return {d.translation().norm(), Eigen::AngleAxisd(d.linear()).angle() * 180 / std::numbers::pi};
}

GlobalRegistrationConfig outdoor_config() {
  GlobalRegistrationConfig c;
  c.feature_downsample.voxel_size = 0.5f;
  c.feature_normals.radius = 1.5f;
  c.fpfh.radius = 3.0f;
  c.icp_downsample.voxel_size = 0.25f;
  // Rings of a spinning LiDAR are ~1 m apart at range: smaller normal radii see one ring
  // (a line) and bias ICP (0.75 m ended 7 cm / 1.1 deg off from 1 m / 10 deg; 1.5 m: 3 cm).
  c.icp_normals.radius = 1.5f;
  c.icp_normals.max_neighbors = 50;
  c.num_threads = 2;
  return c;
}

Viewpoints sensor_origin() {
  Viewpoints v;
  v.positions = {Eigen::Vector3f::Zero()};
  return v;
}

IcpResult coarse_to_fine(const PreparedCloud& source, const PreparedCloud& target,
                         Eigen::Isometry3d T, const IcpConfig& base) {
  IcpResult r;
  for (const double d : {3.0, 1.0, 0.5}) {
    IcpConfig c = base;
    c.max_correspondence_distance = d;
    c.max_iterations = 50;
    r = align_icp(source.icp_points, *target.icp_point_index, target.icp_normals, T, c);
    T = r.T_target_source;
  }
  return r;
}

Eigen::Isometry3d perturb(const Eigen::Isometry3d& T, const Eigen::Vector3d& axis_t,
                          const Eigen::Vector3d& axis_r) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.translation() = axis_t.normalized() * 1.0;  // 1 m
  D.linear() = Eigen::AngleAxisd(10.0 * std::numbers::pi / 180, axis_r.normalized())
                   .toRotationMatrix();  // 10 deg
  return T * D;
}

void check_pair(const char* name, const Cloud& source, const Cloud& target,
                const Eigen::Isometry3d& T_ref) {
  const GlobalRegistrationConfig cfg = outdoor_config();
  const PreparedCloud pt = prepare_cloud(target.points, sensor_origin(), true, cfg);
  const PreparedCloud ps = prepare_cloud(source.points, sensor_origin(), false, cfg);
  // ICP from 1 m / 10 deg off, in several directions.
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> starts = {
      {{1, 0, 0}, {0, 0, 1}},
      {{0, 1, 0}, {0, 0, -1}},
      {{1, 1, 0.3}, {1, 0, 1}},
      {{-1, 0.5, 0}, {0.3, 1, 1}}};
  for (const auto& [at, ar] : starts) {
    const IcpResult r = coarse_to_fine(ps, pt, perturb(T_ref, at, ar), cfg.icp);
    const auto [dt, dr] = pose_error(r.T_target_source, T_ref);
    std::printf("%s ICP from 1 m / 10 deg: %.3f m %.3f deg, rmse %.3f fitness %.3f\n", name, dt, dr,
                r.inlier_rmse, r.fitness);
    EXPECT_LT(dt, 0.05) << name;
    EXPECT_LT(dr, 0.5) << name;
  }
  // Globally from identity.
  const GlobalRegistrationResult g = register_prepared(ps, pt, cfg);
  ASSERT_TRUE(g.found()) << name;
  const auto [dt, dr] = pose_error(g.best().refined.T_target_source, T_ref);
  std::printf(
      "%s global: %.3f m %.3f deg, rmse %.3f fitness %.3f, corr %zu, ransac %lld it %lld "
      "val, %.2f s + prep %.2f s\n",
      name, dt, dr, g.best().refined.inlier_rmse, g.best().refined.fitness, g.correspondences,
      g.ransac.iterations, g.ransac.validations, g.times.total, ps.times.total + pt.times.total);
  EXPECT_LT(dt, 0.05) << name;
  EXPECT_LT(dr, 0.5) << name;
}

TEST(RealPairs, SmallGicp) {
  const Cloud s = load(kData / "small_gicp/source.ply");
  const Cloud t = load(kData / "small_gicp/target.ply");
  const Eigen::Isometry3d T =
      to_offsets(read_matrix(kData / "small_gicp/T_target_source.txt"), s, t);
  check_pair("small_gicp", s, t, T);
}

TEST(RealPairs, FastGicp) {
  // koide3/fast_gicp's gicp_test: target 251370668.pcd, source 251371071.pcd, and
  // relative.txt is T_target_source (its error is relative.inverse() * estimate).
  const Cloud s = load(kData / "fast_gicp/251371071.pcd");
  const Cloud t = load(kData / "fast_gicp/251370668.pcd");
  const Eigen::Isometry3d T = to_offsets(read_matrix(kData / "fast_gicp/relative.txt"), s, t);
  check_pair("fast_gicp", s, t, T);
}

TEST(RealPairs, LocusGarageLandsInMap) {
  const Cloud s = load(kData / "locus_garage/query_82_garage.pcd");
  const Cloud t = load(kData / "locus_garage/reference_82_garage.pcd");
  GlobalRegistrationConfig cfg = outdoor_config();
  // A garage map is small and sparse (8k points): finer features.
  cfg.feature_downsample.voxel_size = 0.25f;
  cfg.feature_downsample.isolated.enabled = false;
  cfg.icp_downsample.isolated.enabled = false;
  cfg.feature_normals.radius = 0.75f;
  cfg.fpfh.radius = 1.5f;
  cfg.icp_downsample.voxel_size = 0.1f;
  cfg.icp_normals.radius = 0.4f;
  const Viewpoints none;  // map has no single sensor origin: orient toward the interior
  const PreparedCloud pt = prepare_cloud(t.points, none, true, cfg);
  const PreparedCloud ps = prepare_cloud(s.points, sensor_origin(), false, cfg);
  const GlobalRegistrationResult g = register_prepared(ps, pt, cfg);
  ASSERT_TRUE(g.found());
  const IcpResult& r = g.best().refined;
  // Both clouds are sparse (the map ~0.2 m between points): Eq. 19's RMSE over inliers at
  // the 0.5 m ICP distance is dominated by the spacing. A last ICP pass at 0.2 m (about the
  // map's spacing) gives the RMSE of the points that do lie on the map's surfaces.
  IcpConfig tight = cfg.icp;
  tight.max_correspondence_distance = 0.2;
  const IcpResult f =
      align_icp(ps.icp_points, *pt.icp_point_index, pt.icp_normals, r.T_target_source, tight);
  std::printf(
      "locus_garage: at 0.5 m rmse %.3f m fitness %.3f; at 0.2 m rmse %.3f m fitness "
      "%.3f (%zu inliers); corr %zu, ambiguity %.2f\n",
      r.inlier_rmse, r.fitness, f.inlier_rmse, f.fitness, f.num_inliers, g.correspondences,
      g.ambiguity_ratio);
  EXPECT_GT(r.fitness, 0.8);
  EXPECT_LE(f.inlier_rmse, 0.05);
  EXPECT_GT(f.fitness, 0.5);
  // Lands in the map: nearly every scan point lies within 0.2 m of the map's points.
  EXPECT_GT(f.fitness, 0.9);
}

}  // namespace
}  // namespace adit::registration
