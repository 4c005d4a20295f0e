#pragma once
// One call of Localizer::localize (private to the Localizer): the state of one request and
// its stages, in the order run() takes them. All state is the call's own; the map is shared
// and only read.

#include <chrono>
#include <string>
#include <vector>

#include "adit/localize/verdict.hpp"
#include "localizer_impl.hpp"
#include "refinement.hpp"

namespace adit::localize::detail {

class LocalizeCall {
 public:
  /// Validates the scan, prepares it (features, surface measurement) and sets the call's
  /// band. Throws UnusableInput for a scan that cannot be registered or a bad region.
  LocalizeCall(const Localizer::Impl& map, const PointCloud& scan, const Trajectory& trajectory,
               const LocalizeOptions& options);

  LocalizationResult run();

 private:
  using Clock = std::chrono::steady_clock;

  // The stages.
  bool search();                // match, RANSAC, refine; false when out of time (r_ says so)
  void rematch();               // nothing fits: match harder, sample longer
  void search_along_drifts();   // nothing fits: candidates placed along the map's drifts
  void widen_band();            // the best fit's residuals fill the band: judge in its own
  void probe_turns();           // about to be localized: poses turned off it compete
  void meet_look_alikes();      // about to be localized: the copies of the place compete
  LocalizationResult answer();  // the best pose in the scan's own frame, grid and trajectory

  // What the stages share.
  Verdict judge() const;
  void consider(const std::vector<registration::RansacCandidate>& more, bool from_drift_search);
  void drop_tilted(std::vector<Refined>& candidates) const;
  registration::RansacConfig ransac_config() const;
  bool nothing_fits() const { return verdict_.reason == Reason::no_overlap; }
  /// The best fit scores below drift_recheck_below: maybe a look-alike the descriptors found.
  bool weak_fit() const {
    return !refined_.empty() && refined_.front().h.score < cfg_.drift_recheck_below;
  }
  void stage(const char* name);
  bool out_of_time() const;
  void time_out(const char* after);

  const Localizer::Impl& map_;
  const PointCloud& scan_;
  const Trajectory& trajectory_;
  const LocalizeOptions& options_;
  Clock::time_point start_, lap_;
  LocalizerConfig cfg_;  // the Localizer's, adapted to this call (band, gravity)
  PreparedScan q_;
  MapRegion region_;
  MapSurface surface_;
  std::vector<Refined> refined_;  // verified candidates, best first
  Verdict verdict_;
  LocalizationResult r_;
};

}  // namespace adit::localize::detail
