#pragma once
// Which cloud attribute a PCD field or PLY property fills, by its name, and how one
// point's values become a CloudBuilder point. Shared by the PCD and PLY readers.
//
// Names (case-insensitive): x, y, z; intensity, i, scalar_intensity; time, timestamp,
// t, gps_time, scalar_gpstime; ring; label, class, classification. Ring and class
// values outside their integer range are saturated (NaN becomes 0). Time is seconds;
// the PCD reader scales an integer-typed `t` field from nanoseconds (Ouster's layout).

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <optional>
#include <string_view>

#include "cloud_builder.hpp"

namespace adit::io::detail {

enum class Slot : std::uint8_t { x, y, z, intensity, time, ring, classification };
constexpr std::size_t kSlotCount = 7;

inline bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char p, char q) {
           return std::tolower(static_cast<unsigned char>(p)) ==
                  std::tolower(static_cast<unsigned char>(q));
         });
}

inline std::optional<Slot> slot_for_name(std::string_view name) {
  const auto any = [&](std::initializer_list<std::string_view> names) {
    return std::any_of(names.begin(), names.end(), [&](auto n) { return iequals(name, n); });
  };
  if (any({"x"})) return Slot::x;
  if (any({"y"})) return Slot::y;
  if (any({"z"})) return Slot::z;
  if (any({"intensity", "i", "scalar_intensity"})) return Slot::intensity;
  if (any({"time", "timestamp", "t", "gps_time", "scalar_gpstime"})) return Slot::time;
  if (any({"ring"})) return Slot::ring;
  if (any({"label", "class", "classification"})) return Slot::classification;
  return std::nullopt;
}

/// One point's values by slot; unfilled slots stay 0.
using SlotValues = std::array<double, kSlotCount>;

template <class T>
T saturate(double v) {
  if (!(v > 0.0)) return 0;  // also NaN
  constexpr double hi = static_cast<double>(std::numeric_limits<T>::max());
  return v >= hi ? std::numeric_limits<T>::max() : static_cast<T>(v);
}

/// `origin` is added in double before the builder sees the point (files that store
/// offsets from a stated origin).
inline void add_point(CloudBuilder& builder, const SlotValues& v,
                      const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  builder.add(origin.x() + v[0], origin.y() + v[1], origin.z() + v[2], static_cast<float>(v[3]),
              v[4], saturate<std::uint16_t>(v[5]), saturate<std::uint8_t>(v[6]));
}

/// Which optional attributes the cloud gets, from the slots a file fills.
inline CloudBuilder::Attributes attributes_of(const std::array<bool, kSlotCount>& filled) {
  CloudBuilder::Attributes a;
  a.intensity = filled[static_cast<std::size_t>(Slot::intensity)];
  a.time = filled[static_cast<std::size_t>(Slot::time)];
  a.ring = filled[static_cast<std::size_t>(Slot::ring)];
  a.classification = filled[static_cast<std::size_t>(Slot::classification)];
  return a;
}

}  // namespace adit::io::detail
