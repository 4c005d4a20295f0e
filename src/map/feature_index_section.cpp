// The package's stored FPFH index: which descriptors it covers and how its config is
// recorded in the JSON header.

#include "package_format.hpp"

namespace adit::map::detail {

std::vector<std::uint8_t> valid_features(const Eigen::Ref<const registration::Features>& f) {
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(f.cols()));
  for (Eigen::Index i = 0; i < f.cols(); ++i) valid[i] = f.col(i).cwiseAbs().sum() > 0.f;
  return valid;
}

nlohmann::json index_config_json(const registration::FeatureIndexConfig& c) {
  return {{"search", c.search == registration::FeatureSearch::exact ? "exact" : "approximate"},
          {"trees", c.trees},
          {"leaf_size", c.leaf_size},
          {"seed", c.seed}};
}

std::optional<registration::FeatureIndexConfig> index_config_from_json(const nlohmann::json& j) {
  if (!j.is_object()) return std::nullopt;
  const auto search = j.find("search"), trees = j.find("trees"), leaf = j.find("leaf_size");
  if (search == j.end() || trees == j.end() || leaf == j.end() || !search->is_string() ||
      !trees->is_number_integer() || !leaf->is_number_integer())
    return std::nullopt;
  registration::FeatureIndexConfig c;
  if (*search == "exact")
    c.search = registration::FeatureSearch::exact;
  else if (*search == "approximate")
    c.search = registration::FeatureSearch::approximate;
  else
    return std::nullopt;
  c.trees = trees->get<int>();
  c.leaf_size = leaf->get<int>();
  // Packages before the seed was recorded built their trees unseeded: restored, not rebuilt.
  if (const auto seed = j.find("seed"); seed != j.end() && seed->is_number_unsigned())
    c.seed = seed->get<std::uint32_t>();
  return c;
}

}  // namespace adit::map::detail
