// The public adit::registration::PointIndex (include/adit/registration/point_index.hpp).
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

const flann::SearchParams kExact(-1, 0.0f, true);

// The one nearest point within a squared radius, without the heap and the allocation of
// flann::KNNRadiusResultSet (ICP and verification ask this for every point, every step).
// Keeps the first of equally near points, as that set does.
class NearestWithin : public flann::ResultSet<float> {
 public:
  explicit NearestWithin(float squared_radius) : best_(squared_radius) {}
  bool full() const override { return true; }
  void addPoint(float dist, std::size_t index) override {
    if (dist >= best_) return;
    best_ = dist;
    index_ = static_cast<int>(index);
  }
  float worstDist() const override { return best_; }
  Neighbor result() const { return index_ < 0 ? Neighbor{} : Neighbor{index_, best_}; }

 private:
  float best_;
  int index_ = -1;
};

// The nearest points within a squared radius, at most `capacity` of them (0: all), written
// into the caller's vector (reused across queries: no allocation once it has grown). Keeps
// and orders them as flann::KNNRadiusResultSet and RadiusResultSet do: by distance, then
// index; a full set drops its farthest.
class NearestKWithin : public flann::ResultSet<float> {
 public:
  NearestKWithin(float squared_radius, std::size_t capacity, std::vector<Neighbor>& out)
      : worst_(squared_radius), capacity_(capacity), out_(out) {
    out_.clear();
  }
  bool full() const override { return true; }
  void addPoint(float dist, std::size_t index) override {
    if (dist >= worst_) return;
    const Neighbor n{static_cast<int>(index), dist};
    if (capacity_ == 0) {
      out_.push_back(n);
      return;
    }
    if (out_.size() == capacity_) {
      std::pop_heap(out_.begin(), out_.end(), before);
      out_.pop_back();
    }
    out_.push_back(n);
    if (out_.size() == capacity_) {
      if (heap_)
        std::push_heap(out_.begin(), out_.end(), before);
      else
        std::make_heap(out_.begin(), out_.end(), before);
      heap_ = true;
      worst_ = out_.front().squared_distance;
    }
  }
  float worstDist() const override { return worst_; }
  void finish() { std::sort(out_.begin(), out_.end(), before); }

 private:
  static bool before(const Neighbor& a, const Neighbor& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.index < b.index);
  }
  float worst_;
  std::size_t capacity_;
  std::vector<Neighbor>& out_;
  bool heap_ = false;
};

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
  NearestWithin rs(r2);
  impl_->index.findNeighbors(rs, query.data(), kExact);
  return rs.result();
}

void PointIndex::knn(const Eigen::Vector3f& query, int k, std::vector<Neighbor>& out) const {
  out.clear();
  if (k <= 0) return;
  const std::size_t kk = std::min<std::size_t>(static_cast<std::size_t>(k), points_.size());
  NearestKWithin rs(std::numeric_limits<float>::max(), kk, out);
  impl_->index.findNeighbors(rs, query.data(), kExact);
  rs.finish();
}

void PointIndex::radius(const Eigen::Vector3f& query, float radius, std::vector<Neighbor>& out,
                        int max_neighbors) const {
  out.clear();
  if (!(radius > 0.f)) return;
  NearestKWithin rs(radius * radius, static_cast<std::size_t>(std::max(0, max_neighbors)), out);
  impl_->index.findNeighbors(rs, query.data(), kExact);
  rs.finish();
}

}  // namespace adit::registration
