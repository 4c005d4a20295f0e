// adit-map align SOURCE TARGET: global registration of one cloud to another (FPFH, RANSAC,
// ICP), printing T_target_source, inlier RMSE, the ambiguity ratio and per-stage times.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "adit/io/read.hpp"
#include "adit/registration/global_registration.hpp"
#include "commands.hpp"

namespace adit::map_tools {
namespace {

struct AlignOptions {
  std::string source, target, reference;
  float voxel = 0.5f, normal_radius = 1.0f, fpfh_radius = 2.5f, icp_voxel = 0.2f,
        icp_normal_radius = 0.5f;
  int num_threads = 2;
  bool interior = false;
};

Eigen::Isometry3d read_matrix(const std::string& path) {
  std::ifstream in(path);
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i)
    if (!(in >> m(i / 4, i % 4))) throw std::runtime_error(path + ": expected a 4x4 matrix");
  Eigen::Isometry3d T;
  T.matrix() = m;
  return T;
}

int run_align(const AlignOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const PointCloud src = io::read_cloud(o.source).cloud;
  const PointCloud tgt = io::read_cloud(o.target).cloud;
  // Both clouds in the target's offset frame, so float offsets stay small.
  PointCloud src_local = src;
  set_origin(src_local, tgt.origin);
  registration::GlobalRegistrationConfig c;
  c.feature_downsample.voxel_size = o.voxel;
  c.feature_normals.radius = o.normal_radius;
  c.fpfh.radius = o.fpfh_radius;
  c.icp_downsample.voxel_size = o.icp_voxel;
  c.icp_normals.radius = o.icp_normal_radius;
  c.num_threads = o.num_threads;
  c.fpfh.num_threads = o.num_threads;
  // Normals face each file's own (0,0,0), where a single scan's sensor sits, unless the
  // clouds are drift maps without a sensor position (--interior).
  registration::Viewpoints views;
  if (!o.interior) views.positions = {(-tgt.origin).cast<float>()};
  const auto r = registration::register_global(src_local.points, views, tgt.points, views, c);
  const double read_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - r.times.total;
  if (!r.found()) {
    std::cout << "no alignment found (" << r.correspondences << " correspondences)\n";
    return failure;
  }
  const auto& best = r.best().refined;
  // T_target_source in the files' own coordinates.
  Eigen::Isometry3d to_local = Eigen::Isometry3d::Identity();
  to_local.translation() = -tgt.origin;
  const Eigen::Isometry3d T = to_local.inverse() * best.T_target_source * to_local;
  std::printf("T_target_source (%s -> %s):\n", o.source.c_str(), o.target.c_str());
  for (int i = 0; i < 4; ++i)
    std::printf("  %12.6f %12.6f %12.6f %14.6f\n", T(i, 0), T(i, 1), T(i, 2), T(i, 3));
  std::printf("inlier RMSE   %.4f m   fitness %.3f   inliers %zu   ambiguity ratio %.2f\n",
              best.inlier_rmse, best.fitness, best.num_inliers, r.ambiguity_ratio);
  const auto& s = r.times;
  std::printf(
      "time          %.3f s (read %.3f, downsample %.3f, normals %.3f, fpfh %.3f, index %.3f, "
      "matching %.3f, ransac %.3f, icp %.3f)\n",
      s.total + read_s, read_s, s.downsample, s.normals, s.fpfh, s.feature_index, s.matching,
      s.ransac, s.icp);
  if (!o.reference.empty()) {
    const Eigen::Isometry3d ref = read_matrix(o.reference);
    const Eigen::Isometry3d d = ref.inverse() * T;
    std::printf("vs reference  %.3f m, %.3f deg\n", d.translation().norm(),
                Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI);
  }
  return ok;
}

}  // namespace

void add_align_command(CLI::App& app) {
  auto o = std::make_shared<AlignOptions>();
  auto* cmd = app.add_subcommand(
      "align",
      "Globally register SOURCE to TARGET (FPFH features, RANSAC with edge-length pruning, "
      "point-to-plane ICP) and print T_target_source, inlier RMSE and time per stage. Defaults "
      "suit mine maps (0.5 m voxels, 1 m normals, 2.5 m FPFH); open outdoor scans want larger "
      "normal and FPFH radii (e.g. --normal-radius 1.5 --fpfh-radius 3 --icp-voxel 0.25 "
      "--icp-normal-radius 1.5).");
  cmd->add_option("source", o->source, "cloud to move")->required()->check(CLI::ExistingFile);
  cmd->add_option("target", o->target, "cloud to align to")->required()->check(CLI::ExistingFile);
  cmd->add_option("--voxel", o->voxel, "feature voxel, m")->capture_default_str();
  cmd->add_option("--normal-radius", o->normal_radius, "feature normals radius, m")
      ->capture_default_str();
  cmd->add_option("--fpfh-radius", o->fpfh_radius, "FPFH radius, m")->capture_default_str();
  cmd->add_option("--icp-voxel", o->icp_voxel, "ICP voxel, m")->capture_default_str();
  cmd->add_option("--icp-normal-radius", o->icp_normal_radius, "ICP normals radius, m")
      ->capture_default_str();
  cmd->add_option("--threads", o->num_threads, "worker threads")->capture_default_str();
  cmd->add_flag("--interior", o->interior,
                "orient normals toward the drift's interior (clouds without a sensor at the "
                "file's origin, e.g. maps) instead of toward (0,0,0)");
  cmd->add_option("--reference", o->reference,
                  "4x4 reference T_target_source (text) to print the error against")
      ->check(CLI::ExistingFile);
  cmd->callback([o] {
    const int rc = run_align(*o);
    if (rc != ok) throw CLI::RuntimeError(rc);
  });
}

}  // namespace adit::map_tools
