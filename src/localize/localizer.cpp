#include "adit/localize/localizer.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "localize_call.hpp"
#include "localizer_impl.hpp"

namespace adit::localize {

namespace {

// The map's surface as the package records it; a package packed before it did is measured
// now, on its own points (its voxels are coarser than the pack-time measurement's cells).
registration::SurfaceStats map_surface(const map::MapPackage& map, const LocalizerConfig& c) {
  const auto header = nlohmann::json::parse(map.header_json(), nullptr, false);
  if (!header.is_discarded() && header.contains("build") && header["build"].contains("surface")) {
    const auto& j = header["build"]["surface"];
    registration::SurfaceStats s;
    s.samples = j.value("samples", 0);
    s.spacing_m = j.value("spacing_m", 0.0);
    s.spacing_p90_m = j.value("spacing_p90_m", 0.0);
    s.radius_m = j.value("radius_m", 0.0);
    s.noise_samples = j.value("noise_samples", 0);
    s.noise_m = j.value("noise_m", 0.0);
    s.noise_p90_m = j.value("noise_p90_m", 0.0);
    s.residual_samples = j.value("residual_samples", 0);
    s.residual_m = j.value("residual_m", 0.0);
    if (s.residual_samples > 0 && std::isfinite(s.residual_m)) return s;
  }
  registration::SurfaceStats s = registration::measure_surface(map.point_index(), c.scan_surface);
  const registration::Points& points = map.point_index().points();
  const registration::Normals normals(map.normals().begin(), map.normals().end());
  registration::measure_residual(points, map.point_index(), normals, c.verification.search_radius,
                                 s, c.scan_surface);
  return s;
}

}  // namespace

Localizer::Impl::Impl(std::shared_ptr<const map::MapPackage> m, const LocalizerConfig& c)
    : map(std::move(m)),
      config(c),
      normals(map->normals().begin(), map->normals().end()),
      occupancy(map->point_index().points(), c.verification.free_space.voxel),
      surface(map_surface(*map, c)) {
  if (!config.drift_search.enabled) return;
  drift_places = localize::drift_places(map->point_index(), normals, config.drift_search);
  const auto& points = map->point_index().points();
  drift_surface = SurfaceCells(points, normals, config.drift_search.hit_voxel);
  drift_planes = SurfaceCells(points, normals, config.drift_search.settle_voxel);
}

std::vector<registration::RansacCandidate> Localizer::Impl::drift_candidates(
    const detail::PreparedScan& q, const MapRegion& region, bool gravity_aligned,
    const std::optional<Eigen::Isometry3d>& rival_of) const {
  std::vector<DriftAxis> places;
  for (const auto& p : drift_places)
    if (region.contains(p.centre.cast<float>())) places.push_back(p);
  DriftQuery dq{q.coarse, q.coarse_normals, q.coarse_icp, q.centroid.cast<float>(), {}, {}};
  if (!q.origins.positions.empty()) dq.sensor = q.middle().cast<float>();
  dq.rival_of = rival_of;
  const DriftMap dm{places, map->point_index(), normals, drift_surface, drift_planes};
  std::vector<registration::RansacCandidate> out;
  for (const auto& T : drift_hypotheses(dq, dm, gravity_aligned, config.drift_search)) {
    out.emplace_back();
    out.back().T_target_source = T;
  }
  return out;
}

namespace {

// Takes the map's build parameters when the package records them, so query features
// are computed at the map's scales.
void adopt_build_parameters(const map::MapPackage& map, LocalizerConfig& c) {
  const auto header = nlohmann::json::parse(map.header_json(), nullptr, false);
  if (header.is_discarded() || !header.contains("build")) return;
  const auto& b = header["build"];
  auto get = [&b](const char* section, const char* key, auto& value) {
    if (b.contains(section) && b[section].contains(key) && b[section][key].is_number())
      value = b[section][key].get<std::decay_t<decltype(value)>>();
  };
  get("downsample", "voxel_size", c.coarse.voxel_size);
  get("normals", "radius", c.coarse_normals.radius);
  get("normals", "max_neighbors", c.coarse_normals.max_neighbors);
  get("fpfh", "radius", c.fpfh.radius);
  get("fpfh", "max_neighbors", c.fpfh.max_neighbors);
}

}  // namespace

Localizer::Localizer(std::shared_ptr<const map::MapPackage> map)
    : Localizer(std::move(map), LocalizerConfig{}) {}

Localizer::Localizer(std::shared_ptr<const map::MapPackage> map, const LocalizerConfig& config) {
  if (!map) throw std::invalid_argument("Localizer needs a map package");
  LocalizerConfig c = config;
  adopt_build_parameters(*map, c);
  impl_ = std::make_unique<Impl>(std::move(map), c);
}

Localizer::~Localizer() = default;
Localizer::Localizer(Localizer&&) noexcept = default;
Localizer& Localizer::operator=(Localizer&&) noexcept = default;

const map::MapPackage& Localizer::map() const {
  return *impl_->map;
}

LocalizationResult Localizer::localize(const PointCloud& scan, const Trajectory& trajectory,
                                       const LocalizeOptions& options) const {
  return detail::LocalizeCall(*impl_, scan, trajectory, options).run();
}

}  // namespace adit::localize
