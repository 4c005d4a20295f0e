#pragma once
// Everything the Localizer does, with defaults and units. Feature scales are taken from
// the map package's build parameters when it records them (FPFH depends on density:
// query features must be computed at the map's voxel size).

#include <vector>

#include "adit/localize/drift_search.hpp"
#include "adit/localize/look_alikes.hpp"
#include "adit/localize/verdict.hpp"
#include "adit/localize/verification.hpp"
#include "adit/registration/downsample.hpp"
#include "adit/registration/feature_matching.hpp"
#include "adit/registration/fpfh.hpp"
#include "adit/registration/icp.hpp"
#include "adit/registration/normals.hpp"
#include "adit/registration/ransac.hpp"
#include "adit/registration/surface_stats.hpp"

namespace adit::localize {

/// The measurements behind these defaults: docs/calibration-history.md.
struct LocalizerConfig {
  int min_points = 200;  ///< fewer scan points after NaN removal: refused (422)

  /// Coarse cloud for features and RANSAC: the map's voxel (0.5 m by default).
  registration::DownsampleConfig coarse;
  /// Fine cloud for ICP and verification.
  registration::DownsampleConfig fine = [] {
    registration::DownsampleConfig c;
    c.voxel_size = 0.2f;
    return c;
  }();
  registration::NormalConfig coarse_normals;  ///< radius 1 m, as the map
  registration::NormalConfig fine_normals = [] {
    registration::NormalConfig c;
    c.radius = 0.6f;
    return c;
  }();
  registration::InteriorConfig interior;  ///< normal orientation without a trajectory
  registration::FpfhConfig fpfh;          ///< radius 2.5 m, as the map
  registration::MatchConfig matching = [] {
    registration::MatchConfig c;
    c.k = 3;  // NOTES.md: 1-NN FPFH rarely repeats between a mobile scan and a map
    c.checks = 128;
    c.num_threads = 2;
    return c;
  }();
  /// At most this many query descriptors are matched (0: all), evenly spread over the scan;
  /// RANSAC still validates against every coarse point. More gave the same verdicts, slower.
  int max_matched_features = 2000;
  registration::RansacConfig ransac = [] {
    registration::RansacConfig c;
    c.max_iterations = 200'000;
    // As in the engine's global registration (GlobalRegistrationConfig::ransac): look-alike
    // poses collect as many correspondence inliers as the truth, so N from the best inlier
    // ratio stops too early and a half-of-best gate drops the truth; every hypothesis kept
    // goes through coarse ICP, where look-alikes merge.
    c.min_iterations = 50'000;
    c.candidate_ratio = 0.25;
    // Few: each costs a coarse ICP, and gravity-aligned RANSAC hands on more distinct poses
    // than 6-DoF; 32 gave the same verdicts, slower.
    c.num_hypotheses = 16;
    c.distinct_translation = 2.0;
    c.distinct_rotation_deg = 20.0;
    c.num_threads = 2;
    // Validation on a strided subset of the coarse points, and with gravity_aligned a sample
    // pair's heights must agree (m): cheaper, with the same outcomes.
    c.max_validation_points = 3000;
    c.vertical_tolerance = 0.5;
    return c;
  }();
  /// A second RANSAC among the matches farther than the scan's radius plus this margin (m)
  /// from where the best hypothesis puts the scan, with this share of the first one's
  /// sample floor and validations; its best `elsewhere_hypotheses` join the candidates.
  /// The first search can crowd out a look-alike place; this one wins back right answers
  /// (iPad, mostly) for little RANSAC time.
  bool search_elsewhere = true;
  double elsewhere_margin = 5.0;
  int elsewhere_hypotheses = 4;
  double elsewhere_share = 0.4;
  /// When nothing found fits (`no_overlap`), candidates placed along the map's drifts
  /// (drift_search.hpp) get the same refinement, and the verdict a stricter margin
  /// (VerdictConfig::ambiguity_ratio_drift): it finds plain-drift scans whose true pose
  /// RANSAC never proposes; only refused scans and loading a map pay for it.
  DriftSearchConfig drift_search;
  /// When nothing found fits (`no_overlap`), the scan's descriptors are matched again with
  /// this many times `matching.checks` (1: never) and searched as before, ahead of the drift
  /// search. Which neighbours the approximate FPFH search returns depends on the package's
  /// randomized kd-trees: more checks keep an unlucky package from missing a scan.
  int rematch_checks_factor = 4;
  /// ... and RANSAC draws this many times its sample floor (1: as many as the first search):
  /// a 6-DoF iPad scan's 3-point samples are rarely all true. Only answers headed for
  /// `no_overlap` pay.
  int rematch_iterations_factor = 20;
  /// The drift search also runs when the best fit scores below this (0: only when nothing
  /// fits): a weak fit may be a look-alike place that the descriptors found instead of the
  /// scan's own. Off (0) since the look-alike check, which catches those for less time.
  double drift_recheck_below = 0.0;
  /// A fit about to be `localized` meets the map's own look-alikes of its place
  /// (look_alikes.hpp), refined from where each copy would put the scan: a scan's own
  /// descriptors often never propose the true one of two twins.
  LookAlikeConfig look_alikes;
  /// ICP in stages of shrinking correspondence distance (m).
  double icp_coarse_distance = 1.0;
  int icp_coarse_iterations = 15;  ///< coarse ICP runs on every hypothesis: kept short
  /// Coarse ICP iterates on at most this many coarse points, evenly spread (0: all); the
  /// coarse ranking still scores all of them. On fewer it can stop in a basin slid off the truth.
  int icp_coarse_max_points = 1500;
  /// Coarse ICP may weigh residuals with a robust kernel, its width in coarse cells (none:
  /// least squares). Tukey at one cell holds a short iPad scan's true pose where least squares
  /// slides it off, but it tipped a look-alike negative over the wider band's verdict
  /// (docs/calibration.md): off.
  registration::RobustKernel icp_coarse_kernel = registration::RobustKernel::none;
  double icp_coarse_kernel_cells = 1.0;
  /// Floor on RANSAC samples with gravity_aligned: a 2-point sample is all true matches (w^2)
  /// far more often than a 6-DoF 3-point one (w^3), so far fewer samples find one as surely.
  int gravity_min_iterations = 2500;
  double icp_fine_distance = 0.3;
  /// Fine ICP is polished with this robust kernel and width (m) from where least squares
  /// settles (none: no polish): iPad dust just above the floor pulls least squares low and
  /// tilted, and a kernel from the start would narrow fine ICP's basin.
  registration::RobustKernel icp_fine_kernel = registration::RobustKernel::cauchy;
  double icp_fine_kernel_scale = 0.1;
  /// Fine ICP iterates on at most this many fine points, evenly spread (0: all); more do not
  /// sharpen a pose on 0.5 m map voxels. Verification and the reported information
  /// matrix use every fine point.
  int icp_max_points = 4000;
  /// ... and with gravity_aligned at most this many: the IMU holds the tilt that an iPad's
  /// strip of wall fixes worst, so fewer suffice; 6-DoF keeps `icp_max_points`, which an iPad
  /// scan needed.
  int gravity_icp_max_points = 2000;
  registration::IcpConfig icp = [] {
    registration::IcpConfig c;
    c.num_threads = 2;
    return c;
  }();
  /// Fine ICP and full verification only for the best coarse candidates: at most this many,
  /// and only those scoring at least this share of the best coarse score.
  /// Fewer lost handheld scans' true poses, which the coarse score ranks low; a candidate
  /// under half the best never came within the verdict's ambiguity ratio once refined.
  int max_fine_hypotheses = 12;
  double fine_score_ratio = 0.5;
  /// After the best, fine ICP only for candidates that can still decide the verdict: whose
  /// coarse score reaches the verdict's min_score, or is a rival's share of a fit that does
  /// (the fine score stays under the coarse one, whose band is wider). A scan of elsewhere
  /// then refines one candidate a round instead of twelve.
  bool fine_only_deciders = true;
  /// Ranking after coarse ICP: looser than the final verification, since coarse ICP on
  /// 0.5 m voxels stops a few centimetres to decimetres from the optimum.
  VerificationConfig coarse_verification = [] {
    VerificationConfig c;
    c.distance = 0.3;
    c.normal_angle_deg = 45.0;
    return c;
  }();
  /// A best fit weak along a direction (a featureless drift's axis) is refined again from
  /// poses shifted this far (m) both ways along it; a shift that ICP does not pull back is a
  /// slid competitor and joins the hypotheses, so the verdict can weigh it. RANSAC need not
  /// find one; the probe costs nothing where no fit is weak.
  std::vector<double> slide_probe_m = {2.5, 7.5};
  /// A fit about to be `localized` is refined again from its pose turned both ways about each
  /// scan axis through the scan's centroid, by angles that move the scan's farthest points
  /// this far (m; empty: never; turn_probe.hpp): past fine ICP's reach, so that a start can
  /// settle in another basin: a short scan's fit can rest tilted off its true pose, which
  /// scores higher and which no search proposed (docs/calibration.md).
  std::vector<double> turn_probe_m = {0.5, 1.0};
  /// Hypotheses closer than this after ICP are one (m, deg).
  double merge_translation = 0.5;
  double merge_rotation_deg = 5.0;
  /// A gravity-aligned claim is refused when the refined pose tilts the scan more (deg).
  double max_gravity_tilt_deg = 3.0;
  /// With gravity_aligned every ICP holds the scan's z axis up to this standard deviation
  /// (deg; 0: free tilt), as the sender's IMU levelled it: an iPad's roll and pitch are what
  /// its strip of wall fixes worst, and a finer map does not fix them.
  double gravity_tilt_sigma_deg = 0.2;
  /// The scan's surface is measured on its fine cloud (as the map's at pack time), on at
  /// most this many points.
  registration::SurfaceStatsConfig scan_surface = [] {
    registration::SurfaceStatsConfig c;
    c.max_samples = 5000;
    return c;
  }();
  /// The verification band (`verification.distance`, m) of a call is band_sigmas times the
  /// fit sigma measured from map and scan (SurfaceStats::residual_m of each: the residual
  /// scale of a true fit), at least the configured distance (below which ICP's convergence on
  /// the map's voxels, not noise, limits a true fit) and at most max_band_cells of the map's
  /// cell (a wider band admits poses slid across the drift). The residual test
  /// (VerdictConfig::max_rmse_ratio) and the fine ICP kernel scale with it.
  /// docs/calibration.md has the figures.
  double band_sigmas = 3.0;
  double max_band_cells = 0.4;
  /// A best fit refused because its residuals fill the band (a bent map, a changed mine) gets
  /// a second verdict in a band of band_sigmas x its own residuals' core sigma (up to the cap).
  bool widen_band = true;
  /// Every ICP of a call stops once a step moves the scan by less than this share of the
  /// call's band (registration::IcpConfig::min_step; 0: only the RMSE criterion).
  double icp_min_step_band_share = 0.01;
  VerificationConfig verification;
  VerdictConfig verdict;
};

}  // namespace adit::localize
