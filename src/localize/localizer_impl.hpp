#pragma once
// What a Localizer builds once per map (private to the Localizer): the package, the config
// with the map's build parameters adopted, and the structures every call reads.

#include <memory>
#include <optional>
#include <vector>

#include "adit/localize/drift_search.hpp"
#include "adit/localize/free_space.hpp"
#include "adit/localize/localizer.hpp"
#include "adit/localize/localizer_config.hpp"
#include "adit/localize/look_alikes.hpp"
#include "adit/localize/surface_cells.hpp"
#include "adit/map/package.hpp"
#include "adit/registration/surface_stats.hpp"
#include "map_region.hpp"
#include "scan_preparation.hpp"

namespace adit::localize {

struct Localizer::Impl {
  std::shared_ptr<const map::MapPackage> map;
  LocalizerConfig config;
  registration::Normals normals;  // copied once: the algorithms take std::vector
  OccupancyGrid occupancy;
  std::vector<DriftAxis> drift_places;  // see drift_search.hpp
  SurfaceCells drift_surface;           // coarse cells that count a candidate's hits
  SurfaceCells drift_planes;            // finer, whose planes settle the best candidates
  registration::SurfaceStats surface;   // the map's, as recorded at pack time

  Impl(std::shared_ptr<const map::MapPackage> m, const LocalizerConfig& c);

  /// Candidates from the drift search at the places inside `region`, as coarse hypotheses;
  /// with `rival_of`, only look-alikes of that fit.
  std::vector<registration::RansacCandidate> drift_candidates(
      const detail::PreparedScan& q, const MapRegion& region, bool gravity_aligned,
      const std::optional<Eigen::Isometry3d>& rival_of) const;

  /// The package builds the FPFH index once at load; the Localizer only queries it.
  const registration::FeatureIndex& features() const { return map->feature_index(); }
  MapDescriptors descriptors() const {
    return {map->point_index(), map->features(), map->feature_valid(), map->feature_index()};
  }
};

}  // namespace adit::localize
