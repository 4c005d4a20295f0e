#pragma once
// The real wiring: a map package file -> a MapEntry whose localize function is a
// Localizer over the loaded, immutable package.

#include "map_registry.hpp"
#include "options.hpp"

namespace adit::server {

/// Loads the package named by `spec` for a Localizer with `config`; throws
/// std::runtime_error naming the file and the problem (missing, corrupt, wrong version, ...).
MapEntry load_map(const MapSpec& spec, const localize::LocalizerConfig& config);

}  // namespace adit::server
