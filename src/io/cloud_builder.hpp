#pragma once
// Collects points given in absolute double coordinates into a PointCloud.
// The origin is the first finite point rounded down to whole metres, so that
// float32 inputs (e.g. UTM stored as float) are kept exactly and doubles keep
// sub-millimetre steps over kilometres. Non-finite points are dropped and counted.

#include <cmath>
#include <cstdint>

#include "adit/cloud.hpp"

namespace adit::io::detail {

class CloudBuilder {
 public:
  struct Attributes {
    bool intensity = false, time = false, ring = false, classification = false;
  };

  explicit CloudBuilder(Attributes a) : attrs_(a) {}

  /// Reserves for `n` points; callers pass a count already bounded by the input size.
  void reserve(std::size_t n) {
    cloud_.points.reserve(n);
    if (attrs_.intensity) cloud_.intensity.reserve(n);
    if (attrs_.time) cloud_.time.reserve(n);
    if (attrs_.ring) cloud_.ring.reserve(n);
    if (attrs_.classification) cloud_.classification.reserve(n);
  }

  /// Adds one point; returns false (and counts it) when a coordinate is not finite.
  bool add(double x, double y, double z, float intensity = 0.f, double time = 0.0,
           std::uint16_t ring = 0, std::uint8_t classification = 0) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      ++dropped_;
      return false;
    }
    if (cloud_.points.empty() && !origin_set_) {
      cloud_.origin = {std::floor(x), std::floor(y), std::floor(z)};
      origin_set_ = true;
    }
    const Eigen::Vector3d& o = cloud_.origin;
    cloud_.points.emplace_back(static_cast<float>(x - o.x()), static_cast<float>(y - o.y()),
                               static_cast<float>(z - o.z()));
    if (attrs_.intensity) cloud_.intensity.push_back(intensity);
    if (attrs_.time) cloud_.time.push_back(time);
    if (attrs_.ring) cloud_.ring.push_back(ring);
    if (attrs_.classification) cloud_.classification.push_back(classification);
    return true;
  }

  /// Fixes the origin before the first point (e.g. to a LAS header's offset).
  void set_origin(const Eigen::Vector3d& o) {
    cloud_.origin = o;
    origin_set_ = true;
  }

  std::uint64_t dropped() const { return dropped_; }
  PointCloud take() { return std::move(cloud_); }

 private:
  Attributes attrs_;
  PointCloud cloud_;
  bool origin_set_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace adit::io::detail
