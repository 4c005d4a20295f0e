#pragma once
// Localizer: one scan (+ optional trajectory) against one map package.
// localize() is const and thread-safe; the package is immutable and shared.

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "adit/cloud.hpp"
#include "adit/localize/result.hpp"
#include "adit/trajectory.hpp"

namespace adit::map {
class MapPackage;
}

namespace adit::localize {

/// A search restriction in grid coordinates: a sphere, or a named zone of the package.
struct Prior {
  Eigen::Vector3d grid = Eigen::Vector3d::Zero();  ///< easting, northing, height, m
  double radius_m = 0;
};

/// Per-request options (the server's query parameters / options JSON).
struct LocalizeOptions {
  bool gravity_aligned = false;  ///< the scan's z is up: search x, y, z, yaw only
  std::optional<Prior> prior;    ///< restrict the search to this sphere
  std::string zone;              ///< or to this named zone of the map package
  int max_hypotheses = 5;        ///< distinct candidates returned
  int timeout_ms = 30000;        ///< wall-clock budget; past it, reason `timeout`
  double tolerance_m = 0.3;      ///< 1σ along a degenerate direction still accepted
  double tolerance_deg = 1.0;
  std::uint64_t seed = 1;  ///< results are deterministic per seed
};

/// Inputs the caller got wrong (too few points, bad zone name, ...): HTTP 422 / CLI 2.
class UnusableInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LocalizerConfig;  // defined in localizer_config.hpp
namespace detail {
class LocalizeCall;  // one call's stages (src/localize/localize_call.hpp)
}

class Localizer {
 public:
  explicit Localizer(std::shared_ptr<const map::MapPackage> map);
  Localizer(std::shared_ptr<const map::MapPackage> map, const LocalizerConfig& config);
  ~Localizer();
  Localizer(Localizer&&) noexcept;
  Localizer& operator=(Localizer&&) noexcept;

  /// `scan` in its own frame; `trajectory` (may be empty) gives T_scan_sensor poses.
  LocalizationResult localize(const PointCloud& scan, const Trajectory& trajectory,
                              const LocalizeOptions& options) const;

  const map::MapPackage& map() const;

 private:
  struct Impl;
  friend class detail::LocalizeCall;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit::localize
