// The drift search: places along the map's drifts with their axes, and a scan the descriptor
// search misses placed onto the right one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>

#include "adit/localize/drift_search.hpp"
#include "adit/localize/localizer.hpp"
#include "adit/localize/localizer_config.hpp"
#include "synthetic_drift.hpp"
#include "synthetic_package.hpp"

using namespace adit;

namespace {

const Eigen::Vector3d kGridOrigin(300000.0, 700000.0, 100.0);

// A drift's centre line: 40 m along +x, a left turn of radius 15 m, 40 m along +y.
struct CentreLine {
  Eigen::Vector2d position, tangent;
};
CentreLine l_drift(double s) {
  const double arc = 0.5 * M_PI * 15.0;
  if (s <= 40.0) return {{s, 0.0}, {1.0, 0.0}};
  if (s <= 40.0 + arc) {
    const double a = (s - 40.0) / 15.0;
    return {{40.0 + 15.0 * std::sin(a), 15.0 - 15.0 * std::cos(a)}, {std::cos(a), std::sin(a)}};
  }
  return {{55.0, 15.0 + (s - 40.0 - arc)}, {0.0, 1.0}};
}
constexpr double kLength = 80.0 + 0.5 * M_PI * 15.0;

// The L-shaped drift's surface: 4 m wide, walls 3.5 m, arched roof; 0.1 m spacing, 1 cm noise.
std::vector<Eigen::Vector3d> l_drift_surface(std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  for (double s = 0; s <= kLength; s += 0.1) {
    const CentreLine c = l_drift(s);
    const Eigen::Vector2d left(-c.tangent.y(), c.tangent.x());
    test::drift_cross_section([&](double u, double z) {
      const Eigen::Vector2d p = c.position + u * left;
      pts.emplace_back(p.x() + noise(rng), p.y() + noise(rng), z + noise(rng));
    });
  }
  return pts;
}

}  // namespace

TEST(DriftSearch, ADriftsAxisIsTheDirectionItsNormalsAvoid) {
  std::mt19937 rng(3);
  const auto surface = l_drift_surface(rng);
  registration::Points points;
  registration::Normals normals;
  std::vector<int> near;
  // The first leg's wall, floor and roof normals, from the surface's construction.
  for (const auto& p : surface) {
    if (p.x() < 10.0 || p.x() > 20.0 || p.y() > 3.0) continue;
    near.push_back(static_cast<int>(points.size()));
    points.push_back(p.cast<float>());
    if (std::abs(std::abs(p.y()) - 2.0) < 0.05 && p.z() > 0.1 && p.z() < 3.4)
      normals.emplace_back(0.0f, p.y() > 0 ? -1.0f : 1.0f, 0.0f);
    else
      normals.emplace_back(0.0f, 0.0f, p.z() < 1.0 ? 1.0f : -1.0f);
  }
  const auto d = localize::drift_axis(points, normals, near);
  ASSERT_TRUE(d.has_value());
  EXPECT_GT(std::abs(d->axis.x()), std::cos(1.0 * M_PI / 180));
  EXPECT_NEAR(d->centre.y(), 0.0, 0.2);
  EXPECT_FALSE(localize::drift_axis(points, normals, {0, 1, 2}).has_value());
}

TEST(DriftSearch, PlacesLieOnTheDriftsCentreLineWithItsDirection) {
  std::mt19937 rng(4);
  const test::SyntheticPackage packed(test::as_cloud(l_drift_surface(rng), kGridOrigin),
                                      "drift-places");
  const auto& package = *packed.package();
  const registration::Normals normals(package.normals().begin(), package.normals().end());
  const localize::DriftSearchConfig config;
  const auto places = localize::drift_places(package.point_index(), normals, config);
  // About one place per place_spacing of drift.
  EXPECT_GT(places.size(), 0.5 * kLength / config.place_spacing);
  EXPECT_LT(places.size(), 2.0 * kLength / config.place_spacing);
  const Eigen::Vector3d to_local = package.origin() - kGridOrigin;
  int off_line = 0, wrong_axis = 0;
  for (const auto& p : places) {
    const Eigen::Vector3d c = p.centre + to_local;
    double best = 1e9, at = 0;
    for (double s = 0; s <= kLength; s += 0.05) {
      const double d = (c.head<2>() - l_drift(s).position).norm();
      if (d < best) best = d, at = s;
    }
    const CentreLine nearest = l_drift(at);
    if (best > 0.5) ++off_line;
    if (std::abs(p.axis.head<2>().dot(nearest.tangent)) < std::cos(10.0 * M_PI / 180)) ++wrong_axis;
  }
  std::printf("%zu places, %d off the centre line, %d with the wrong axis\n", places.size(),
              off_line, wrong_axis);
  // The drift's two dead ends pull their places' centroids inward: a few may stray.
  EXPECT_LE(off_line, 4);
  EXPECT_LE(wrong_axis, 4);
}

namespace {

// Where the scan's sensor walks: `left` m left of the centre line, `height` m above the
// floor, seeing the surface within `range` m of it.
struct Walk {
  double left = 0.0;
  double height = 1.5;
  double range = 1e9;
};

// The surface within 20 m of the bend's middle, resurveyed (other noise), in a scan frame
// turned 30 deg in yaw and, unless levelled, tilted 4 and 3 deg; with a walk through the
// bend.
struct BendScan {
  PointCloud cloud;
  Trajectory walk;
  Eigen::Isometry3d T_local_scan = Eigen::Isometry3d::Identity();
};
BendScan bend_scan(bool levelled, const Walk& w = {}) {
  BendScan b;
  std::mt19937 rescan(6);
  const double middle = 40.0 + 0.25 * M_PI * 15.0;
  const Eigen::Vector2d bend = l_drift(middle).position;
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.52, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (!levelled)
    R = R * Eigen::AngleAxisd(0.07, Eigen::Vector3d::UnitY()) *
        Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitX());
  b.T_local_scan.linear() = R;
  b.T_local_scan.translation() = Eigen::Vector3d(bend.x(), bend.y(), w.height);
  const Eigen::Isometry3d T_scan_local = b.T_local_scan.inverse();
  std::vector<Eigen::Vector3d> sensors;
  for (double s = middle - 16.0, t = 0; t < 32.0; s += 1.0, t += 1.0) {
    const CentreLine c = l_drift(s);
    const Eigen::Vector2d at = c.position + w.left * Eigen::Vector2d(-c.tangent.y(), c.tangent.x());
    Eigen::Isometry3d T_local_sensor = Eigen::Isometry3d::Identity();
    T_local_sensor.linear() =
        Eigen::AngleAxisd(std::atan2(c.tangent.y(), c.tangent.x()), Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    T_local_sensor.translation() = Eigen::Vector3d(at.x(), at.y(), w.height);
    sensors.push_back(T_local_sensor.translation());
    b.walk.poses.push_back({t, T_scan_local * T_local_sensor});
  }
  for (const auto& p : l_drift_surface(rescan))
    if ((p.head<2>() - bend).norm() < 20.0 &&
        std::any_of(sensors.begin(), sensors.end(),
                    [&](const Eigen::Vector3d& q) { return (p - q).norm() < w.range; }))
      b.cloud.points.push_back((T_scan_local * p).cast<float>());
  return b;
}

// The package's map frame from the drift's local frame (grid = local + kGridOrigin).
Eigen::Isometry3d map_from_local(const map::MapPackage& package) {
  return Eigen::Isometry3d(Eigen::Translation3d(kGridOrigin - package.origin()));
}

// Translation (m) and rotation (deg) between an estimate and the truth.
std::pair<double, double> pose_error(const Eigen::Isometry3d& estimate,
                                     const Eigen::Isometry3d& truth) {
  return {(estimate.translation() - truth.translation()).norm(),
          Eigen::AngleAxisd(estimate.linear().transpose() * truth.linear()).angle() * 180 / M_PI};
}

}  // namespace

TEST(DriftSearch, FindsTheTruePoseOfAScanTheDescriptorSearchMissed) {
  std::mt19937 rng(5);
  const test::SyntheticPackage packed(test::as_cloud(l_drift_surface(rng), kGridOrigin),
                                      "drift-scan");
  const auto& package = packed.package();
  const Eigen::Isometry3d T_map_local = map_from_local(*package);

  // One scan descriptor is matched, so the descriptor search has nothing to propose.
  for (const bool gravity_aligned : {false, true}) {
    const BendScan scan = bend_scan(gravity_aligned);
    const Eigen::Isometry3d truth = T_map_local * scan.T_local_scan;
    for (const bool search : {false, true}) {
      localize::LocalizerConfig config;
      config.max_matched_features = 1;
      config.search_elsewhere = false;
      config.drift_search.enabled = search;
      const localize::Localizer localizer(package, config);
      localize::LocalizeOptions options;
      options.gravity_aligned = gravity_aligned;
      const auto r = localizer.localize(scan.cloud, scan.walk, options);
      const auto [dt, dr] = pose_error(r.T_map_scan, truth);
      std::printf("%s, drift search %s: localized=%d reason=%s, error %.3f m %.2f deg\n",
                  gravity_aligned ? "gravity-aligned" : "6-DoF", search ? "on" : "off", r.localized,
                  std::string(localize::reason_name(r.reason)).c_str(), dt, dr);
      if (!search) {
        EXPECT_FALSE(r.localized);
        continue;
      }
      // The best candidate is the truth; the verdict may still call it ambiguous (a fit only
      // the drift search found needs a clearer margin, and plain legs look alike).
      EXPECT_TRUE(r.localized || r.reason == localize::Reason::ambiguous) << r.detail;
      EXPECT_LT(dt, 0.1);
      EXPECT_LT(dr, 0.5);
    }
  }
}

// A handheld sensor is not at the drift's centre: here it walks 1.3 m from the inner wall's
// side of the centre line, 1 m above the floor, seeing 5 m around it. The drift search hangs
// the scan from that sensor at the drift's places, so its candidates start about 1.5 m off;
// settled into the cross-section, the best of them is the truth.
TEST(DriftSearch, SettlesAScanWhoseSensorWalkedOffTheDriftsCentre) {
  std::mt19937 rng(5);
  const test::SyntheticPackage packed(test::as_cloud(l_drift_surface(rng), kGridOrigin),
                                      "drift-settle");
  const auto& package = packed.package();
  const Eigen::Isometry3d T_map_local = map_from_local(*package);

  const BendScan scan = bend_scan(false, {.left = 1.3, .height = 1.0, .range = 5.0});
  const Eigen::Isometry3d truth = T_map_local * scan.T_local_scan;
  for (const int settled : {0, localize::DriftSearchConfig{}.settle_candidates}) {
    localize::LocalizerConfig config;
    config.max_matched_features = 1;
    config.search_elsewhere = false;
    config.drift_search.settle_candidates = settled;
    const localize::Localizer localizer(package, config);
    const auto r = localizer.localize(scan.cloud, scan.walk, {});
    const auto [dt, dr] = pose_error(r.T_map_scan, truth);
    std::printf("%d settled: localized=%d reason=%s, error %.3f m %.2f deg\n", settled, r.localized,
                std::string(localize::reason_name(r.reason)).c_str(), dt, dr);
    if (settled == 0) continue;
    EXPECT_TRUE(r.localized || r.reason == localize::Reason::ambiguous) << r.detail;
    EXPECT_LT(dt, 0.1);
    EXPECT_LT(dr, 0.5);
  }
}
