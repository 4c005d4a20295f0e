// bench_sim [OUT_JSON] [SCRATCH_DIR]: generates the `demo` mine with 20 map sections and
// 2 negatives (no raw frames), times each stage, and writes the figures as JSON.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "adit/sim/scenario.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path out_json = argc > 1 ? argv[1] : "bench_sim.json";
  const fs::path scratch =
      argc > 2 ? fs::path(argv[2]) : fs::temp_directory_path() / "adit_bench_sim";
  adit::sim::ScenarioConfig c;
  c.preset = "demo";
  c.seed = 1;
  c.sections = 20;
  c.raw_frames = "none";
  c.num_threads = 2;
  using clock = std::chrono::steady_clock;
  std::map<std::string, double> stage_seconds;
  std::string stage;
  auto stage_start = clock::now();
  const auto t0 = clock::now();
  try {
    fs::remove_all(scratch);
    const auto s = adit::sim::generate_scenario(
        c, scratch, [&](const std::string& name, std::size_t, std::size_t) {
          const auto now = clock::now();
          if (name != stage) {
            if (!stage.empty())
              stage_seconds[stage.rfind("section ", 0) == 0 ? "sections" : stage] +=
                  std::chrono::duration<double>(now - stage_start).count();
            stage = name;
            stage_start = now;
          }
        });
    const double total = std::chrono::duration<double>(clock::now() - t0).count();
    stage_seconds[stage.rfind("section ", 0) == 0 ? "sections" : stage] +=
        std::chrono::duration<double>(clock::now() - stage_start).count();
    nlohmann::ordered_json j{{"benchmark", "sim_demo_20_sections"},
                             {"preset", c.preset},
                             {"seed", c.seed},
                             {"threads", c.num_threads},
                             {"hardware_threads", std::thread::hardware_concurrency()},
                             {"sections", s.sections},
                             {"triangles", s.triangles},
                             {"map_points", s.map_points},
                             {"mapping_route_m", s.mapping_length_m},
                             {"rays", s.rays},
                             {"total_seconds", total},
                             {"rays_per_second", s.rays / total},
                             {"stage_seconds", stage_seconds},
                             {"target_seconds", 120}};
    std::ofstream o(out_json);
    o << j.dump(2) << '\n';
    std::cout << j.dump(2) << '\n';
    fs::remove_all(scratch);
  } catch (const std::exception& e) {
    std::cerr << "bench_sim: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
