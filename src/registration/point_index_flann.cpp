// The public adit::registration::PointIndex (include/adit/registration/point_index.hpp).
// Not to be confused with the component-internal detail::PointIndex (src/registration/
// point_index.hpp) used by the normal and FPFH stages.
#include "adit/registration/point_index.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <flann/util/result_set.h>

namespace adit::registration {

struct PointIndex::Impl {
  flann::Matrix<float> data;
  flann::KDTreeSingleIndex<flann::L2_Simple<float>> index;
  Impl(flann::Matrix<float> m, int leaf)
      : data(m), index(data, flann::KDTreeSingleIndexParams(leaf, true)) {
    index.buildIndex();
  }
};

namespace {

template <typename ResultSet>
void collect(ResultSet& rs, std::vector<Neighbor>& out) {
  const std::size_t n = rs.size();
  std::vector<std::size_t> idx(n);
  std::vector<float> d(n);
  if (n > 0) rs.copy(idx.data(), d.data(), n, true);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = {static_cast<int>(idx[i]), d[i]};
}

const flann::SearchParams kExact(-1, 0.0f, true);

}  // namespace

PointIndex::PointIndex(Points points, const PointIndexConfig& config) : points_(std::move(points)) {
  if (points_.empty()) throw std::invalid_argument("PointIndex: no points to index");
  if (points_.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("PointIndex: too many points");
  if (config.leaf_max_size < 1) throw std::invalid_argument("PointIndex: leaf_max_size < 1");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!points_[i].allFinite())
      throw std::invalid_argument("PointIndex: point " + std::to_string(i) + " is not finite");
  }
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  // reorder = true: FLANN keeps its own reordered copy of the data.
  flann::Matrix<float> m(points_.front().data(), points_.size(), 3);
  impl_ = std::make_unique<Impl>(m, config.leaf_max_size);
}

PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

Neighbor PointIndex::nearest(const Eigen::Vector3f& query, float max_distance) const {
  const float r2 =
      std::isfinite(max_distance) ? max_distance * max_distance : std::numeric_limits<float>::max();
  flann::KNNRadiusResultSet<float> rs(r2, 1);
  impl_->index.findNeighbors(rs, query.data(), kExact);
  if (rs.size() == 0) return {};
  std::size_t idx = 0;
  float d = 0.f;
  rs.copy(&idx, &d, 1, false);
  return {static_cast<int>(idx), d};
}

void PointIndex::knn(const Eigen::Vector3f& query, int k, std::vector<Neighbor>& out) const {
  out.clear();
  if (k <= 0) return;
  const std::size_t kk = std::min<std::size_t>(static_cast<std::size_t>(k), points_.size());
  flann::KNNRadiusResultSet<float> rs(std::numeric_limits<float>::max(), kk);
  impl_->index.findNeighbors(rs, query.data(), kExact);
  collect(rs, out);
}

void PointIndex::radius(const Eigen::Vector3f& query, float radius, std::vector<Neighbor>& out,
                        int max_neighbors) const {
  out.clear();
  if (!(radius > 0.f)) return;
  const float r2 = radius * radius;
  if (max_neighbors > 0) {
    flann::KNNRadiusResultSet<float> rs(r2, static_cast<std::size_t>(max_neighbors));
    impl_->index.findNeighbors(rs, query.data(), kExact);
    collect(rs, out);
    return;
  }
  flann::RadiusResultSet<float> rs(r2);
  impl_->index.findNeighbors(rs, query.data(), kExact);
  collect(rs, out);
}

}  // namespace adit::registration
