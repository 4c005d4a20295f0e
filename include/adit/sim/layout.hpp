#pragma once
// A mine's drift network: centerlines (floor centre, mine frame, metres, z up), their
// cross-sections, the section type each drift stands for and what is installed in it.
// A drift either starts on its parent's centerline (a branch) or is a root.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace adit::sim {

/// The seed paper's section types plus the hard cases.
enum class SectionType {
  regular_drift,
  irregular_ceiling,
  curved_drift,
  intersection,
  railing_sump,
  straight_featureless,
  twin_drifts,
  ramp,
  niche,
};

const char* section_type_name(SectionType type);

struct DriftProfile {
  double width_m = 4.5;        ///< wall to wall at floor level
  double height_m = 4.5;       ///< floor to crown
  double wall_height_m = 3.0;  ///< where the arch springs
  double rut_depth_m = 0.0;    ///< two wheel ruts when > 0
  /// Top of the nominal section at lateral offset u (|u| <= width/2), above the floor.
  double roof_at(double u) const;
};

struct Infrastructure {
  bool pipes = false;       ///< water/air pipes on the right wall
  bool cables = false;      ///< cable bundle on the left wall
  bool vent_duct = false;   ///< ventilation duct under the roof
  bool rails = false;       ///< rail track on the floor
  bool railings = false;    ///< handrail posts and bars along the right wall (sump)
  bool rock_bolts = false;  ///< bolt plates on the roof and upper walls
  bool door = false;        ///< ventilation door near the drift's end
  bool equipment = false;   ///< a parked loader along the right wall
};

struct Drift {
  std::string name;
  std::vector<Eigen::Vector3d> centerline;  ///< floor centre, at most ~1 m apart
  DriftProfile profile;
  SectionType type = SectionType::regular_drift;
  Infrastructure infra;
  double relief_scale = 1.0;        ///< multiplies every relief amplitude
  double roof_relief_scale = 1.0;   ///< extra factor above the springline (irregular ceiling)
  double overbreak_per_100m = 6.0;  ///< overbreak cavities per 100 m of drift
  double sump_depth_m = 0.0;        ///< floor pit over the last `sump_length_m` when > 0
  double sump_length_m = 8.0;
  int parent = -1;                ///< drift whose centerline this one starts on
  bool in_map = true;             ///< false: a negative drift, never visited by the mapping run
  bool cap_end = true;            ///< dead-end face at the end (false when it runs into a drift)
  std::uint64_t relief_seed = 0;  ///< twin drifts share it (with `relief_shift`)
  Eigen::Vector3d relief_shift = Eigen::Vector3d::Zero();  ///< noise sampled at p - shift

  double length() const;
};

/// A stretch of a drift that stands for one section type (where sections are placed).
struct Zone {
  int drift = 0;
  double from_m = 0, to_m = 0;  ///< arc length along the drift's centerline
  SectionType type = SectionType::regular_drift;
};

struct MineLayout {
  std::string preset;
  std::vector<Drift> drifts;
  std::vector<Zone> zones;
  /// Where the mapping run starts (a root drift's start), and which drift.
  int mapping_root = 0;
};

/// A branch of `parent` starting at arc length `at_m`, heading `turn_rad` from the
/// parent's direction there (positive = left), `length_m` long and straight.
Drift make_branch(const MineLayout& layout, int parent, double at_m, double turn_rad,
                  double length_m, const std::string& name);

/// Appends points every `step` m along a straight line to `to` (excluding the start).
void append_line(std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& to, double step = 1.0);
/// Appends a horizontal arc turning by `angle_rad` (positive = left) with `radius`, with a
/// constant `grade` (dz per horizontal metre), continuing the path's current heading.
void append_arc(std::vector<Eigen::Vector3d>& path, double radius, double angle_rad,
                double grade = 0.0, double step = 1.0);
/// Appends a straight run of horizontal length `length` along the current heading.
void append_straight(std::vector<Eigen::Vector3d>& path, double length, double grade = 0.0,
                     double step = 1.0);

/// Arc-length position along a polyline: point, unit tangent (3-D).
struct PathPoint {
  Eigen::Vector3d position;
  Eigen::Vector3d tangent;
};
PathPoint point_at(const std::vector<Eigen::Vector3d>& path, double s);
double path_length(const std::vector<Eigen::Vector3d>& path);
/// Arc length of the point of `path` closest to `p` (brute force over segments).
double project_onto(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p);

}  // namespace adit::sim
