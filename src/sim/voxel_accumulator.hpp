#pragma once
// Voxel-centroid accumulation whose output does not depend on hash order: points are
// summed in arrival order and cells are emitted sorted by key.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "adit/cloud.hpp"

namespace adit::sim::detail {

class VoxelAccumulator {
 public:
  explicit VoxelAccumulator(double voxel) : voxel_(voxel) {}

  void add(const Eigen::Vector3d& p, float intensity, std::uint8_t label, double time) {
    if (voxel_ <= 0) {
      raw_.push_back({p, intensity, label, time});
      return;
    }
    const auto q = [&](double v) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / voxel_)) +
                                        (1 << 20)) &
             0x1FFFFF;
    };
    const std::uint64_t key = (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
    Cell& c = cells_[key];
    c.sum += p;
    c.intensity += intensity;
    c.time = c.n == 0 ? time : std::min(c.time, time);
    ++c.n;
    ++c.labels[slot(label)];
  }

  /// Centroids in `origin`-relative float offsets (origin subtracted in double).
  PointCloud extract(const Eigen::Vector3d& origin) const {
    PointCloud out;
    out.origin = origin;
    if (voxel_ <= 0) {
      for (const Raw& r : raw_) push(out, r.p, r.intensity, r.label, r.time, origin);
      return out;
    }
    std::vector<std::uint64_t> keys;
    keys.reserve(cells_.size());
    for (const auto& kv : cells_) keys.push_back(kv.first);
    std::sort(keys.begin(), keys.end());
    for (std::uint64_t k : keys) {
      const Cell& c = cells_.at(k);
      int best = 0;
      for (int i = 1; i < 4; ++i)
        if (c.labels[i] > c.labels[best]) best = i;
      push(out, c.sum / c.n, static_cast<float>(c.intensity / c.n), kLabels[best], c.time, origin);
    }
    return out;
  }

  std::size_t size() const { return voxel_ <= 0 ? raw_.size() : cells_.size(); }

 private:
  static constexpr std::uint8_t kLabels[4] = {static_cast<std::uint8_t>(PointLabel::rock),
                                              static_cast<std::uint8_t>(PointLabel::infrastructure),
                                              static_cast<std::uint8_t>(PointLabel::dust),
                                              static_cast<std::uint8_t>(PointLabel::moving)};
  static int slot(std::uint8_t label) {
    for (int i = 0; i < 4; ++i)
      if (kLabels[i] == label) return i;
    return 0;
  }
  static void push(PointCloud& out, const Eigen::Vector3d& p, float intensity, std::uint8_t label,
                   double time, const Eigen::Vector3d& origin) {
    out.points.push_back((p - origin).cast<float>());
    out.intensity.push_back(intensity);
    out.classification.push_back(label);
    out.time.push_back(time);
  }
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double intensity = 0, time = 0;
    std::uint32_t n = 0;
    std::array<std::uint32_t, 4> labels{};
  };
  struct Raw {
    Eigen::Vector3d p;
    float intensity;
    std::uint8_t label;
    double time;
  };
  double voxel_;
  std::unordered_map<std::uint64_t, Cell> cells_;
  std::vector<Raw> raw_;
};

}  // namespace adit::sim::detail
