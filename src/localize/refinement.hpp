#pragma once
// Coarse hypotheses to verified candidates (private to the Localizer): coarse ICP on each,
// where those that converge together merge; a cheap score on the coarse cloud; fine ICP and
// the full verification for the best few that can still decide the verdict; and the slide
// probe on the best one.

#include <functional>
#include <vector>

#include "adit/localize/free_space.hpp"
#include "adit/localize/localizer.hpp"
#include "adit/localize/localizer_config.hpp"
#include "adit/registration/icp.hpp"
#include "adit/registration/point_index.hpp"
#include "adit/registration/ransac.hpp"
#include "scan_preparation.hpp"

namespace adit::localize::detail {

struct Refined {
  Hypothesis h;
  registration::IcpResult icp;
  bool whole_cloud = false;        ///< icp's information and RMSE are over the whole fine cloud
  bool from_drift_search = false;  ///< a drift search candidate, not a descriptor match's
};

/// What refinement reads of the map (map frame), built once per map.
struct MapSurface {
  const registration::PointIndex& index;
  const registration::Normals& normals;
  const OccupancyGrid& occupancy;
};

/// Calls back after each stage ("icp_coarse", "icp_fine", "verification") and asks whether
/// the request is out of time.
struct RefineHooks {
  std::function<void(const char*)> stage = [](const char*) {};
  std::function<bool()> out_of_time = [] { return false; };
};

struct Refinement {
  std::vector<Refined> candidates;  ///< best verification score first
  bool timed_out = false;           ///< stopped after coarse ICP (candidates empty)
};

/// Hypotheses closer than the config's merge distances are one.
bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const LocalizerConfig& c);

/// What a call has found before a round of refinement.
struct Found {
  double passing_best = 0;  ///< the best fit's score if it passes the verdict's min_score
  std::vector<Eigen::Isometry3d> poses;  ///< every refined candidate's pose
};

/// Candidates that coarse ICP brings to a pose already `found` are not refined again.
Refinement refine(const PreparedScan& q,
                  const std::vector<registration::RansacCandidate>& hypotheses,
                  const MapSurface& map, const LocalizerConfig& cfg, const RefineHooks& hooks,
                  const Found& found = {});

/// Starts near the best of `candidates` (best first): each that fine ICP does not pull back to
/// a candidate's pose becomes one, best first again.
void probe_near(std::vector<Refined>& candidates, const std::vector<Eigen::Isometry3d>& starts,
                const PreparedScan& q, const MapSurface& map, const LocalizerConfig& cfg);

/// Verifies every candidate again with cfg's verification (another band), best first.
void rescore(std::vector<Refined>& candidates, const PreparedScan& q, const MapSurface& map,
             const LocalizerConfig& cfg);

/// Adds `more` to `into` (those not the same pose as one there), best score first; the best
/// gets its information over the whole fine cloud, unless it has it already.
void merge(std::vector<Refined>& into, std::vector<Refined> more, const PreparedScan& q,
           const MapSurface& map, const LocalizerConfig& cfg);

}  // namespace adit::localize::detail
