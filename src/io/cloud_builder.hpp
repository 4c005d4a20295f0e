#pragma once
// Collects points given in absolute double coordinates into a PointCloud.
// The origin is the first finite point rounded down to whole metres, so that
// float32 inputs (e.g. UTM stored as float) are kept exactly and doubles keep
// sub-millimetre steps over kilometres. Non-finite points are dropped and counted; a finite
// point beyond the coordinate limits (coordinate_limits.hpp) fails the read, naming it.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "adit/cloud.hpp"
#include "adit/io/coordinate_limits.hpp"
#include "byte_reader.hpp"

namespace adit::io::detail {

class CloudBuilder {
 public:
  struct Attributes {
    bool intensity = false, time = false, ring = false, classification = false;
  };

  CloudBuilder(Attributes a, std::string name) : attrs_(a), name_(std::move(name)) {}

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
    if (cloud_.points.empty() && !origin_set_)
      start_at({std::floor(x), std::floor(y), std::floor(z)});
    const Eigen::Vector3d& o = cloud_.origin;
    const Eigen::Vector3d offset(x - o.x(), y - o.y(), z - o.z());
    if (offset.cwiseAbs().maxCoeff() > kMaxReach) refuse_reach(x, y, z);
    cloud_.points.push_back(offset.cast<float>());
    if (attrs_.intensity) cloud_.intensity.push_back(intensity);
    if (attrs_.time) cloud_.time.push_back(time);
    if (attrs_.ring) cloud_.ring.push_back(ring);
    if (attrs_.classification) cloud_.classification.push_back(classification);
    return true;
  }

  std::uint64_t dropped() const { return dropped_; }
  PointCloud take() { return std::move(cloud_); }

 private:
  void start_at(const Eigen::Vector3d& o) {
    if (o.cwiseAbs().maxCoeff() > kMaxCoordinate)
      fail(name_, "coordinates near (" + text(o) + ") m: beyond " + text(kMaxCoordinate) +
                      " m, which no CRS on Earth reaches; the file's coordinates or scale are "
                      "wrong (big-endian data read as little-endian, a bad LAS scale or offset)");
    cloud_.origin = o;
    origin_set_ = true;
  }
  static std::string text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
  }
  static std::string text(const Eigen::Vector3d& v) {
    return text(v.x()) + ", " + text(v.y()) + ", " + text(v.z());
  }
  [[noreturn]] void refuse_reach(double x, double y, double z) const {
    fail(name_, "point " + std::to_string(cloud_.points.size() + dropped_) + " at (" +
                    text(Eigen::Vector3d(x, y, z)) + ") lies more than " + text(kMaxReach) +
                    " m from the cloud's first point (" + text(cloud_.origin) +
                    "): a mine map or scan spans far less; the file's coordinates or scale "
                    "are wrong");
  }

  Attributes attrs_;
  std::string name_;
  PointCloud cloud_;
  bool origin_set_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace adit::io::detail
