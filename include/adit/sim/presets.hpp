#pragma once
// Named mines: the seed paper's section types, the hard cases, `demo` and `large`.

#include <cstdint>
#include <string>
#include <vector>

#include "adit/sim/layout.hpp"

namespace adit::sim {

struct PresetInfo {
  std::string name;
  std::string description;
};

/// Every preset, in a fixed order.
const std::vector<PresetInfo>& presets();

/// The layout of preset `name`; throws std::invalid_argument naming the presets when
/// `name` is unknown. `seed` varies the relief seeds and small layout details.
MineLayout make_layout(const std::string& name, std::uint64_t seed);

}  // namespace adit::sim
