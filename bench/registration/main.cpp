// bench_registration OUTPUT.json [--repeat N] [--threads T]
// Times every stage of global registration (downsample, normals, FPFH, feature index,
// matching, RANSAC, ICP) on fixed inputs: a synthetic drift pair (tests/registration's
// fixture, fixed seeds) and the small_gicp outdoor pair. Reports the median over N runs.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "adit/io/read.hpp"
#include "adit/registration/global_registration.hpp"
#include "tunnel_fixture.hpp"

using namespace adit::registration;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Case {
  std::string name;
  Points source, target;
  Viewpoints source_views, target_views;
  Eigen::Isometry3d T_ref;
  GlobalRegistrationConfig config;
};

nlohmann::json run(const Case& c, int repeat) {
  std::vector<double> ds, nm, fp, ix, mt, rs, sc, ic, tot;
  nlohmann::json last;
  for (int r = 0; r < repeat; ++r) {
    const PreparedCloud t = prepare_cloud(c.target, c.target_views, true, c.config);
    const PreparedCloud s = prepare_cloud(c.source, c.source_views, false, c.config);
    const GlobalRegistrationResult g = register_prepared(s, t, c.config);
    ds.push_back(s.times.downsample + t.times.downsample);
    nm.push_back(s.times.normals + t.times.normals);
    fp.push_back(s.times.fpfh + t.times.fpfh);
    ix.push_back(s.times.feature_index + t.times.feature_index);
    mt.push_back(g.times.matching);
    rs.push_back(g.times.ransac);
    sc.push_back(g.times.screening);
    ic.push_back(g.times.icp);
    tot.push_back(s.times.total + t.times.total + g.times.total);
    double dt = -1, dr = -1;
    if (g.found()) {
      const Eigen::Isometry3d d = c.T_ref.inverse() * g.best().refined.T_target_source;
      dt = d.translation().norm();
      dr = Eigen::AngleAxisd(d.linear()).angle() * 180 / std::numbers::pi;
    }
    last = {{"source_points", c.source.size()},
            {"target_points", c.target.size()},
            {"source_feature_points", s.feature_points.size()},
            {"target_feature_points", t.feature_points.size()},
            {"source_icp_points", s.icp_points.size()},
            {"target_icp_points", t.icp_points.size()},
            {"correspondences", g.correspondences},
            {"ransac_iterations", g.ransac.iterations},
            {"ransac_validations", g.ransac.validations},
            {"error_m", dt},
            {"error_deg", dr},
            {"inlier_rmse_m", g.found() ? g.best().refined.inlier_rmse : -1.0},
            {"fitness", g.found() ? g.best().refined.fitness : 0.0}};
  }
  nlohmann::json j = last;
  j["name"] = c.name;
  j["repeat"] = repeat;
  j["median_seconds"] = {
      {"downsample", median(ds)},    {"normals", median(nm)},  {"fpfh", median(fp)},
      {"feature_index", median(ix)}, {"matching", median(mt)}, {"ransac", median(rs)},
      {"screening", median(sc)},     {"icp", median(ic)},      {"total", median(tot)}};
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.json [--repeat N] [--threads T]\n", argv[0]);
    return 2;
  }
  int repeat = 3, threads = 2;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--repeat")
      repeat = std::max(1, std::atoi(argv[i + 1]));
    else if (a == "--threads")
      threads = std::max(1, std::atoi(argv[i + 1]));
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<Case> cases;
  {
    const adit::test::SyntheticDrift drift(true);
    Case c;
    c.name = "synthetic_drift";
    const auto tgt = drift.sample(drift.sensor(32.0), 20.0, 30.0, 0.02, 1000);
    const auto world = drift.sample(drift.sensor(46.0), 20.0, 30.0, 0.02, 2000);
    std::mt19937_64 rng(2026);
    c.T_ref = adit::test::random_transform(rng, 20.0, 50.0);
    c.source = adit::test::transform(world, c.T_ref.inverse()).points;
    c.target = tgt.points;
    c.source_views.positions = {(c.T_ref.inverse() * drift.sensor(46.0)).cast<float>()};
    c.target_views.positions = {drift.sensor(32.0).cast<float>()};
    c.config.num_threads = threads;
    cases.push_back(std::move(c));
  }
  try {
    const std::string dir = std::string(ADIT_SHARED_DATA) + "/small_gicp/";
    Case c;
    c.name = "small_gicp";
    c.source = adit::io::read_cloud(dir + "source.ply").cloud.points;
    c.target = adit::io::read_cloud(dir + "target.ply").cloud.points;
    std::ifstream in(dir + "T_target_source.txt");
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i) in >> m(i / 4, i % 4);
    c.T_ref.matrix() = m;
    c.source_views.positions = c.target_views.positions = {Eigen::Vector3f::Zero()};
    c.config.feature_downsample.voxel_size = 0.5f;
    c.config.feature_normals.radius = 1.5f;
    c.config.fpfh.radius = 3.0f;
    c.config.icp_downsample.voxel_size = 0.25f;
    c.config.icp_normals.radius = 1.5f;
    c.config.icp_normals.max_neighbors = 50;
    c.config.num_threads = threads;
    cases.push_back(std::move(c));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "small_gicp skipped: %s\n", e.what());
  }
  nlohmann::json out = {{"threads", threads}, {"cases", nlohmann::json::array()}};
  for (const auto& c : cases) out["cases"].push_back(run(c, repeat));
  std::ofstream f(argv[1]);
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", argv[1]);
    return 1;
  }
  f << out.dump(2) << "\n";
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
