// The map's side of the drift search: its places, found once at load.
#include <Eigen/Eigenvalues>
#include <algorithm>

#include "adit/localize/drift_search.hpp"
#include "adit/registration/downsample.hpp"
#include "adit/registration/parallel.hpp"

namespace adit::localize {

namespace {

// From a wall point to its drift's centre: the surface's centroid within the radius,
// recomputed around itself.
std::optional<DriftAxis> centre_of_drift(const registration::PointIndex& map,
                                         const registration::Normals& normals, Eigen::Vector3f c,
                                         const DriftSearchConfig& config) {
  std::vector<registration::Neighbor> nb;
  std::vector<int> near;
  std::optional<DriftAxis> d;
  for (int it = 0; it < config.centre_iterations; ++it) {
    map.radius(c, static_cast<float>(config.axis_radius), nb);
    near.clear();
    for (const auto& n : nb) near.push_back(n.index);
    d = drift_axis(map.points(), normals, near);
    if (!d) break;
    c = d->centre.cast<float>();
  }
  return d;
}

}  // namespace

std::optional<DriftAxis> drift_axis(const registration::Points& points,
                                    const registration::Normals& normals,
                                    const std::vector<int>& near) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i : near) {
    const Eigen::Vector3d m = normals[static_cast<std::size_t>(i)].cast<double>();
    if (!m.allFinite()) continue;
    scatter += m * m.transpose();
    sum += points[static_cast<std::size_t>(i)].cast<double>();
    ++n;
  }
  if (n < 10) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  DriftAxis d;
  d.centre = sum / n;
  d.axis = eig.eigenvectors().col(0).normalized();
  return d;
}

std::vector<DriftAxis> drift_places(const registration::PointIndex& map,
                                    const registration::Normals& map_normals,
                                    const DriftSearchConfig& config) {
  // One start per cell of the map's surface: the point nearest the cell's centre.
  registration::DownsampleConfig cells;
  cells.voxel_size = static_cast<float>(config.place_spacing);
  cells.isolated.enabled = false;
  const auto& pts = map.points();
  const registration::Points starts = registration::downsample(pts, cells).points;
  // The centre of the drift around each start: the surface's centroid within the radius,
  // recomputed around itself (a tube's centroid lies on its axis). One start per chunk, so
  // the places never depend on the thread count.
  std::vector<std::optional<DriftAxis>> centred(starts.size());
  registration::detail::parallel_chunks(
      static_cast<int>(starts.size()), config.num_threads, [&](int i) {
        centred[static_cast<std::size_t>(i)] =
            centre_of_drift(map, map_normals, starts[static_cast<std::size_t>(i)], config);
      });
  std::vector<DriftAxis> out;
  const double again = 0.5 * config.place_spacing;
  for (const auto& d : centred)
    if (d && std::none_of(out.begin(), out.end(), [&](const DriftAxis& o) {
          return (o.centre - d->centre).norm() < again;
        }))
      out.push_back(*d);
  return out;
}

}  // namespace adit::localize
