#pragma once
#include <vector>

#include "adit/sim/layout.hpp"

namespace adit::sim {
/// Points every <= 1 m along drift d from arc length a to b (either direction).
std::vector<Eigen::Vector3d> sub_path(const Drift& d, double a, double b);
/// How far along d a sensor platform can go (dead-end face or door minus margin).
double usable_end(const Drift& d, double margin);
}  // namespace adit::sim
