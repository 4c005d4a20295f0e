// bench_features OUT.json [--quick]
// Times each feature stage on fixed seeded inputs: a 30 m synthetic drift section
// (50k points + mist -> 0.5 m voxels) for downsampling, normals and FPFH, and a long
// drift (~1e5 FPFH features) for the feature index build and queries.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "adit/registration/downsample.hpp"
#include "adit/registration/feature_matching.hpp"
#include "adit/registration/fpfh.hpp"
#include "adit/registration/normals.hpp"

namespace reg = adit::registration;
using Clock = std::chrono::steady_clock;

namespace {

// Box drift 4.5 m x 4 m along x with non-periodic relief (0.3-0.5 m), plus `mist`
// uniformly in the drift's volume.
reg::Points drift(std::uint32_t seed, float length, int surface_points, int mist) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const auto bump = [](float a, float b) {
    return 0.2f * std::sin(1.3f * a + 0.4f * b) * std::cos(0.9f * b) +
           0.15f * std::sin(0.37f * a + 2.f * b) + 0.1f * std::sin(0.071f * a * (1.f + 0.1f * b));
  };
  reg::Points points;
  points.reserve(static_cast<std::size_t>(surface_points + mist));
  for (int i = 0; i < surface_points; ++i) {
    const float x = length * u(rng), s = 17.f * u(rng);
    if (s < 4.5f)
      points.emplace_back(x, s - 2.25f, bump(x, s));
    else if (s < 8.5f)
      points.emplace_back(x, 2.25f + bump(x, s), s - 4.5f);
    else if (s < 13.f)
      points.emplace_back(x, s - 10.75f, 4.f + bump(x, s));
    else
      points.emplace_back(x, -2.25f + bump(x, s), s - 13.f);
  }
  for (int i = 0; i < mist; ++i) {
    points.emplace_back(length * u(rng), 4.f * u(rng) - 2.f, 0.3f + 3.4f * u(rng));
  }
  return points;
}

double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}

// Median wall time and process CPU time (ms) of `repeats` runs of fn. The machine may be
// shared: CPU time shows the work, wall time what a caller waits.
nlohmann::json timed(int repeats, const std::function<void()>& fn) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = process_cpu_ms();
    const auto t0 = Clock::now();
    fn();
    wall.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    cpu.push_back(process_cpu_ms() - c0);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {{"ms", wall[wall.size() / 2]}, {"cpu_ms", cpu[cpu.size() / 2]}};
}

reg::FpfhResult features_of(const reg::Points& raw, reg::Points* kept = nullptr) {
  const auto down = reg::downsample(raw);
  const auto est = reg::estimate_normals(down.points);
  const auto normals = reg::orient_toward_interior(down.points, est.normals);
  if (kept) *kept = down.points;
  return reg::compute_fpfh(down.points, normals);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT.json [--quick]\n", argv[0]);
    return 2;
  }
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  const int repeats = quick ? 1 : 3;
  nlohmann::json out;
  out["quick"] = quick;
  auto& stages = out["stages"];
  const auto stage = [&](const std::string& name, int reps, const std::function<void()>& fn,
                         const std::function<nlohmann::json()>& facts) {
    nlohmann::json entry = timed(reps, fn);
    entry.update(facts());
    stages[name] = entry;
  };

  // --- Section: 30 m drift, 50k surface points + 2.5k mist.
  const reg::Points raw = drift(1, 30.f, 50000, 2500);
  std::vector<int> kept;
  stage(
      "isolated_removal_r0.5m_k4", repeats, [&] { kept = reg::non_isolated_indices(raw, {}); },
      [&] {
        return nlohmann::json{{"points_in", raw.size()}, {"points_out", kept.size()}};
      });
  reg::DownsampleResult down;
  stage(
      "downsample_voxel_0.5m_with_isolated", repeats, [&] { down = reg::downsample(raw); },
      [&] {
        return nlohmann::json{{"points_in", raw.size()},
                              {"points_out", down.points.size()},
                              {"isolated", down.num_isolated}};
      });
  reg::DownsampleConfig voxel_only;
  voxel_only.isolated.enabled = false;
  reg::DownsampleResult plain;
  stage(
      "downsample_voxel_0.5m_no_isolated", repeats,
      [&] { plain = reg::downsample(raw, voxel_only); },
      [&] {
        return nlohmann::json{{"points_out", plain.points.size()}};
      });
  reg::DownsampleConfig octree = voxel_only;
  octree.mode = reg::CellMode::octree;
  octree.octree_level = 6;  // 30.3 m cube / 64 = 0.47 m cells
  reg::DownsampleResult oct;
  stage(
      "downsample_octree_L6_no_isolated", repeats, [&] { oct = reg::downsample(raw, octree); },
      [&] {
        return nlohmann::json{{"points_out", oct.points.size()}, {"cell_m", oct.cell_size}};
      });

  const reg::Points& pts = down.points;
  reg::NormalEstimate est;
  stage(
      "normals_pca_r1m_nn100", repeats, [&] { est = reg::estimate_normals(pts); },
      [&] {
        return nlohmann::json{{"points", pts.size()}, {"invalid", est.num_invalid}};
      });
  reg::Normals normals;
  stage(
      "orient_interior_r6m_cell2m", repeats,
      [&] { normals = reg::orient_toward_interior(pts, est.normals); },
      [] { return nlohmann::json::object(); });
  reg::Viewpoints trajectory;
  for (float x = 0.f; x <= 30.f; x += 0.1f) trajectory.positions.emplace_back(x, 0.f, 1.5f);
  reg::Normals by_pose;
  stage(
      "orient_viewpoints_nearest_of_301", repeats,
      [&] { by_pose = reg::orient_toward_viewpoints(pts, est.normals, trajectory); },
      [] { return nlohmann::json::object(); });
  for (int threads : {1, 2}) {
    reg::FpfhConfig config;
    config.num_threads = threads;
    reg::FpfhResult fpfh;
    stage(
        "fpfh_r2.5m_nn100_threads" + std::to_string(threads), repeats,
        [&] { fpfh = reg::compute_fpfh(pts, normals, config); },
        [&] {
          return nlohmann::json{{"points", pts.size()}, {"invalid", fpfh.num_invalid}};
        });
  }

  // --- Feature index over ~1e5 map features (a long drift), queried by a scan's features.
  const float map_length = quick ? 150.f : 1500.f;
  const auto map = features_of(drift(2, map_length, static_cast<int>(map_length * 550.f), 0));
  const auto scan = features_of(drift(3, 25.f, 14000, 500));
  out["map_features"] = map.features.cols();
  out["scan_features"] = scan.features.cols();
  reg::FeatureIndexConfig exact_config;
  exact_config.search = reg::FeatureSearch::exact;
  std::unique_ptr<reg::FeatureIndex> exact, approx;
  stage(
      "index_build_exact", repeats,
      [&] { exact = std::make_unique<reg::FeatureIndex>(map.features, map.valid, exact_config); },
      [&] {
        return nlohmann::json{{"features", exact->size()}};
      });
  stage(
      "index_build_approx_4trees", repeats,
      [&] { approx = std::make_unique<reg::FeatureIndex>(map.features, map.valid); },
      [&] {
        return nlohmann::json{{"features", approx->size()}};
      });
  std::vector<std::uint8_t> blob;
  stage(
      "index_serialize_approx", repeats, [&] { blob = approx->serialize(); },
      [&] {
        return nlohmann::json{{"bytes", blob.size()}};
      });
  stage(
      "index_restore_approx", repeats,
      [&] {
        approx = std::make_unique<reg::FeatureIndex>(
            reg::FeatureIndex::restore(map.features, map.valid, {}, blob));
      },
      [&] {
        return nlohmann::json{{"features", approx->size()}};
      });
  reg::FeatureNeighbors truth;
  stage(
      "knn1_exact", 1, [&] { truth = exact->knn(scan.features, 1); },
      [&] {
        return nlohmann::json{{"queries", scan.features.cols()}};
      });
  for (int checks : {32, 128, 512}) {
    for (int threads : {1, 2}) {
      reg::FeatureNeighbors nb;
      stage(
          "knn1_approx_checks" + std::to_string(checks) + "_threads" + std::to_string(threads),
          repeats, [&] { nb = approx->knn(scan.features, 1, checks, threads); },
          [&] {
            int same = 0;
            for (Eigen::Index q = 0; q < nb.indices.cols(); ++q) {
              same += nb.indices(0, q) == truth.indices(0, q);
            }
            return nlohmann::json{{"recall_vs_exact", double(same) / double(nb.indices.cols())}};
          });
    }
  }
  reg::MatchConfig mutual;
  mutual.mutual = true;
  reg::Correspondences corr;
  stage(
      "match_k1_mutual_approx", repeats,
      [&] { corr = approx->match(scan.features, scan.valid, mutual); },
      [&] {
        return nlohmann::json{{"correspondences", corr.size()}};
      });

  std::ofstream file(argv[1]);
  if (!file) {
    std::fprintf(stderr, "cannot write %s\n", argv[1]);
    return 1;
  }
  file << out.dump(2) << "\n";
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
