#include "adit/localize/look_alikes.hpp"

#include <algorithm>
#include <stdexcept>

namespace adit::localize {

std::vector<LookAlike> look_alikes(const MapDescriptors& map, const Eigen::Vector3d& centre,
                                   double radius, const registration::MatchConfig& matching,
                                   const registration::RansacConfig& ransac,
                                   const LookAlikeConfig& config) {
  if (!(radius > 0 && config.margin >= 0 && config.neighbors >= 1 && config.max_look_alikes >= 1 &&
        config.min_fitness >= 0 && config.min_fitness <= 1))
    throw std::invalid_argument(
        "look_alikes: need radius > 0, margin >= 0, neighbors >= 1, max_look_alikes >= 1 and "
        "min_fitness in [0, 1]");
  if (!config.enabled || map.index.size() == 0) return {};
  const auto& points = map.index.points();
  std::vector<registration::Neighbor> near;
  map.index.radius(centre.cast<float>(), static_cast<float>(radius), near);
  std::vector<int> place;
  for (const auto& n : near)
    if (map.valid[static_cast<std::size_t>(n.index)]) place.push_back(n.index);
  // Thinned in the map's own order, which favours no distance from the centre.
  std::sort(place.begin(), place.end());
  if (config.max_features > 0 && static_cast<int>(place.size()) > config.max_features) {
    std::vector<int> kept;
    const double step = static_cast<double>(place.size()) / config.max_features;
    for (double i = 0; i < static_cast<double>(place.size()); i += step)
      kept.push_back(place[static_cast<std::size_t>(i)]);
    place = std::move(kept);
  }
  if (place.size() < 3) return {};

  registration::Points source(place.size());
  registration::Features descriptors(registration::kFpfhBins, static_cast<long>(place.size()));
  for (std::size_t i = 0; i < place.size(); ++i) {
    source[i] = points[static_cast<std::size_t>(place[i])];
    descriptors.col(static_cast<long>(i)) = map.features.col(place[i]);
  }
  registration::MatchConfig mc = matching;
  mc.k = config.neighbors;
  registration::Correspondences matches =
      map.feature_index.match(descriptors, std::vector<std::uint8_t>(place.size(), 1), mc);
  const double r = radius + config.margin;
  std::erase_if(matches, [&](const registration::Correspondence& c) {
    return (points[static_cast<std::size_t>(c.target)].cast<double>() - centre).squaredNorm() <=
           r * r;
  });

  registration::RansacConfig rc = ransac;
  rc.model = registration::RansacModel::gravity_4dof;
  rc.min_iterations = config.min_iterations;
  rc.max_validations = config.max_validations;
  rc.num_hypotheses = config.max_look_alikes;
  rc.max_validation_points = 0;
  std::vector<LookAlike> out;
  if (matches.size() < 2) return out;
  for (const auto& h : registration::ransac(source, map.index, matches, rc).hypotheses)
    if (h.fitness >= config.min_fitness) out.push_back({h.T_target_source, h.fitness});
  return out;
}

}  // namespace adit::localize
