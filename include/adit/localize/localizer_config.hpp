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
    c.threads = 2;
    return c;
  }();
  /// At most this many query descriptors are matched (0: all), evenly spread over the scan;
  /// RANSAC still validates against every coarse point. A 20 m VLP-16 section has ~9000, an
  /// iPad 10 m section ~1000. 2000 gave the verdicts of 5000 on the calibration seeds (1-3:
  /// five feature presets and the twin and straight drifts, 189 in-map sections and 42
  /// negatives per search; and gravity-aligned with 5% stray points on the 54 twin and
  /// straight sections, where one went from `ambiguous` to `no_overlap`), as 2500 had
  /// before; held out (seeds 4-8) too. Matching took 62 -> 33 ms (seeds 4-5, quiet machine).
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
    // 16, not 32: each costs a coarse ICP, and gravity-aligned RANSAC hands on 2-3 times as
    // many distinct poses as 6-DoF. On the calibration seeds (1-3: five feature presets and
    // the twin and straight drifts, 189 in-map sections and 42 negatives per search) 16
    // (with icp_coarse_max_points 750) gave every section the verdict and correctness of 32
    // (with 1500) in both searches; on the 45 gravity-aligned iPad sections alone, 16 cut
    // coarse ICP 111 -> 79 ms. With 1500 points and the rematch's 20x samples (the defaults
    // now) the gravity-aligned verdicts are again those of 32, and 6-DoF differs only in 5
    // iPad sections the rematch gained. Seeds 4-5, quiet machine: coarse ICP gravity-aligned
    // 124 -> 78 ms, 6-DoF 71 -> 63 ms.
    c.num_hypotheses = 16;
    c.distinct_translation = 2.0;
    c.distinct_rotation_deg = 20.0;
    c.num_threads = 2;
    // Cheaper with the same outcomes on the 54 sections: validation on 3000 coarse points,
    // and with gravity_aligned a sample pair's heights must agree (RANSAC 161 -> 98 ms).
    c.max_validation_points = 3000;
    c.vertical_tolerance = 0.5;
    return c;
  }();
  /// A second RANSAC among the matches farther than the scan's radius plus this margin (m)
  /// from where the best hypothesis puts the scan, with this share of the first one's
  /// sample floor and validations; its best `elsewhere_hypotheses` join the candidates.
  /// The first search can crowd out a look-alike place: on the twin-drift presets (seeds
  /// 1, 2; 18 sections, 6-DoF) two scans were localized on the twin 40 m away and, on the
  /// straight featureless drift, one reversed 77 m off; with the second search all three
  /// are `ambiguous`. Shares 1.0 and 0.4 gave the same outcomes.
  /// With the look-alike check (`look_alikes` below), which proposes the copy of a found
  /// place directly, this no longer decides a wrong answer: with both this and the drift
  /// search's recheck off, the calibration sets (432 look-alike and 180 feature-preset
  /// sections) gave no wrong answer and p50 fell 25-30%, but one right answer was lost
  /// (intersection s1, iPad 10 m, 6-DoF). On the iPad sections of five feature presets
  /// (seeds 1-3, Localizer seeds 1-2, 84 per search) this search alone gives back 2 right
  /// answers (6-DoF, 48 -> 50) and 1 (gravity-aligned, 55 -> 56), as many as with the recheck
  /// on too, for ~15-25 ms of RANSAC; the recheck's ~130 ms are what the p50 lost.
  bool search_elsewhere = true;
  double elsewhere_margin = 5.0;
  int elsewhere_hypotheses = 4;
  double elsewhere_share = 0.4;
  /// When nothing found fits (`no_overlap`), candidates placed along the map's drifts
  /// (drift_search.hpp) get the same refinement, and the verdict a stricter margin
  /// (VerdictConfig::ambiguity_ratio_drift). The demo's ipad_30m_08 was no_overlap in every
  /// upload format; now its best candidate is the truth (0.02 m, 0.36 deg) and the answer
  /// `ambiguous` (ratio 0.72). On 90 in-map sections of five feature presets (seeds 2-3)
  /// correct answers rose 75 -> 76 (6-DoF) and 76 -> 78 (gravity-aligned), none wrong, 0/20
  /// negatives localized. It costs a refused scan about 0.5 s, and loading the demo map
  /// (62 864 points) 0.3 s more.
  DriftSearchConfig drift_search;
  /// When nothing found fits (`no_overlap`), the scan's descriptors are matched again with
  /// this many times `matching.checks` (1: never) and searched as before, ahead of the drift
  /// search. Which neighbours the approximate FPFH search returns depends on the package's
  /// randomized kd-trees (their seed is recorded in the package): of six packs of the demo
  /// map with unseeded trees, one left zeb_revo_20m_04 `no_overlap` (45.7 m off); at 256 and
  /// 512 checks that package localizes it (0.02 m).
  int rematch_checks_factor = 4;
  /// ... and RANSAC draws this many times its sample floor (1: as many as the first search).
  /// A 6-DoF iPad scan has few correspondences and few true ones among them (a 3-point
  /// sample is all true with probability w^3): of the 45 iPad sections of the five feature
  /// presets (seeds 1-3, 6-DoF), 8 were `no_overlap` with no hypothesis near the truth; with
  /// 1 000 000 samples in the first search 3, with 5x in the rematch 5, with 20x 4 (and 4
  /// more correct answers, none wrong). Gravity-aligned (44 of 45 correct) did not change,
  /// nor did negatives (0 of 30 localized, both searches). Held out (seeds 4-8), 6-DoF iPad
  /// gained 1 of 75. Only answers headed for `no_overlap` pay: on 20 negative VLP-16 and
  /// ZEB-REVO scans (seeds 4-5, quiet machine) the rematch took 0.49-0.53 s at 1x and
  /// 0.95-1.09 s at 20x, the whole answer 2.5 s and 2.8-2.9 s.
  int rematch_iterations_factor = 20;
  /// The drift search also runs when the best fit scores below this (0: only when nothing
  /// fits): a weak fit may be a look-alike place that the descriptors found instead of the
  /// scan's own. With 5% stray points on twin drifts the descriptors found only the twin
  /// 40 m away in 13 answers (gravity-aligned, scores 0.45-0.56; the truth would have
  /// scored 0.67-0.88) and 2 (6-DoF, up to 0.67). Rechecked below 0.7 all 15 are
  /// `ambiguous`; 17 right answers on the same twins become `ambiguous` too (their twin is
  /// found), and none changes on the five feature presets (twin seeds 1-3, straight 2,
  /// intersection 1, curved 2, Localizer seeds 1-2, four variants: 432 in-map sections;
  /// feature presets seeds 2-3, both searches: 180). At 0.6 one wrong answer stayed. Same
  /// p50 time on the feature presets. Off (0) since the look-alike check: see
  /// `search_elsewhere` for what turning it off measured.
  double drift_recheck_below = 0.0;
  /// A fit about to be `localized` meets the map's own look-alikes of its place
  /// (look_alikes.hpp), refined from where each copy would put the scan. In the held-out
  /// benchmark at aceb4cd, 6 of the 7 answers localized more than 1 m off were on the twin
  /// 40 m away, and in 5 the scan's descriptors never proposed the true copy. On the
  /// calibration sets (twin s1-3, straight s2, intersection s1, curved s2, Localizer seeds
  /// 1-2, four variants: 432 in-map sections; five feature presets s2-3, both searches: 180)
  /// the one wrong answer left (twin s1, VLP-16 10 m, gravity + stray points) became
  /// `ambiguous` with its best on the truth, 15 right answers on the twins became `ambiguous`
  /// (ratios 0.96-1.00: the copies are identical there), and nothing else changed. The search
  /// costs a localized answer ~35-40 ms (p95 61), the refinement of copies ~50-140 ms where
  /// there are any (19 of 146 localized answers on the look-alike set, 69 of 166 on the
  /// feature presets, mostly slides along plain stretches).
  LookAlikeConfig look_alikes;
  /// ICP in stages of shrinking correspondence distance (m).
  double icp_coarse_distance = 1.0;
  int icp_coarse_iterations = 15;  ///< coarse ICP runs on every hypothesis: kept short
  /// Coarse ICP iterates on at most this many coarse points, evenly spread (0: all); the
  /// coarse ranking still scores all of them. 1500 and 3000 gave the outcomes of all on the
  /// 54 sections below (6-DoF and gravity-aligned); a 10 m VLP-16 section has ~12 000. 750
  /// kept every outcome on the calibration seeds 1-3 (189 in-map sections per search) and
  /// halved coarse ICP again, but in the held-out run (seeds 4-8) it left one 6-DoF iPad
  /// section (intersection s5, 20 m) localized 0.43 m off, where 1500 gives 0.008 m: coarse
  /// ICP on fewer points stops in a slid basin that fine ICP's 0.3 m does not leave.
  int icp_coarse_max_points = 1500;
  /// Floor on RANSAC samples with gravity_aligned. A sample is all true matches with
  /// probability w^3 (6-DoF, 3 points) or w^2 (2 points), so N samples of 3 find one as surely
  /// as N2 = N^(2/3) ln(1/(1-p))^(1/3) samples of 2: the 6-DoF floor of 50 000 is worth
  /// 2 260 at p = 0.99 (w = 4.5%). On the calibration seeds (as `max_matched_features`) 2500
  /// and 5000 gave every gravity-aligned verdict of 20 000. RANSAC took 50 -> 17 ms and a
  /// refused scan's rematch 1.07 -> 0.36 s (seeds 4-5, quiet machine).
  int gravity_min_iterations = 2500;
  double icp_fine_distance = 0.3;
  /// Fine ICP is polished with this robust kernel and width (m) from where least squares
  /// settles (none: no polish). Simulated iPad scans are about half dust
  /// (median 47% of the points), and the dust just above the floor lies within
  /// `icp_fine_distance` of it: in plain least squares it pulled two held-out gravity-aligned
  /// 20 m sections 0.12-0.14 m too low and tilted 6-DoF fits 0.5-0.8 deg. On the calibration
  /// seeds (1-3: five feature presets and the twin and straight drifts, 189 in-map sections
  /// and 42 negatives per search) correct answers were, without a kernel / Cauchy 0.05 / 0.1
  /// / 0.2 m: gravity-aligned 134 / 133 / 135 / 134, 6-DoF 124 / 130 / 132 / 129; localized
  /// outside 0.1 m / 0.5 deg 1 / 0 / 0 / 1 and 8 / 2 / 0 / 3; every change on the iPad but
  /// one (0.05: a VLP-16 section became `ambiguous`); no negative localized. Open3D's
  /// point-to-plane ICP started at the truth of nine iPad sections (curved, irregular ceiling and
  /// regular drift, seed 2) settles 0.20-0.70 deg off without a kernel and 0.13-0.46 deg with
  /// Cauchy 0.1. Dropping non-planar fine points (surface variation > 0.1) instead removed the dust
  /// but also rails, pipes and edges, and lost sections the kernel keeps. A kernel from the start
  /// narrows fine ICP's basin: in the held-out run a VLP-16 and a ZEB-REVO section became
  /// `ambiguous` against a copy of their own pose 0.6 m away that least squares pulls in and
  /// merges; hence the polish, which gave the calibration outcomes of the kernel alone (135 and 132
  /// correct). Held out (seeds 4-8, 25 per cell) iPad 10 / 20 / 30 m rose from 22 / 23 / 24 to 22 /
  /// 25 / 25 (gravity-aligned) and from 19 / 23 / 20 to 22 / 25 / 23 (6-DoF), none lost.
  registration::RobustKernel icp_fine_kernel = registration::RobustKernel::cauchy;
  double icp_fine_kernel_scale = 0.1;
  /// Fine ICP iterates on at most this many fine points, evenly spread (0: all). The map is
  /// 0.5 m voxels, so more do not sharpen the pose: on 54 simulated sections (6 presets x 9
  /// in-map sections, seeds 1-2) 8000 and 4000 gave the outcomes of all (up to 45k points;
  /// rotation errors moved by <= 0.07 deg). Verification and the reported information
  /// matrix use every fine point.
  int icp_max_points = 4000;
  /// ... and with gravity_aligned at most this many: the IMU holds the tilt that an iPad's
  /// strip of wall fixes worst. On the calibration seeds (see `max_matched_features`) 2000
  /// gave the verdicts of 4000 in both searches, and held out (seeds 4-8) every
  /// gravity-aligned one; but a held-out 6-DoF iPad 10 m section (railing_sump s7) was
  /// `no_overlap` with 2000 or 3000 points and localized (0.06 m) with 4000, so 6-DoF keeps
  /// 4000. Fine ICP took 161 -> 78 ms (gravity-aligned, seeds 4-5, quiet machine).
  int gravity_icp_max_points = 2000;
  registration::IcpConfig icp = [] {
    registration::IcpConfig c;
    c.num_threads = 2;
    return c;
  }();
  /// Fine ICP and full verification only for the best coarse candidates: at most this many,
  /// and only those scoring at least this share of the best coarse score.
  /// Measured on the intersection preset: ranking by the coarse score and refining only the
  /// best 6 lost the true pose of handheld scans, so the count stays high. The share: on 54
  /// simulated sections (6 presets, 6-DoF and gravity-aligned) 0.5 gave every outcome of 0
  /// (refine all) at half the fine-ICP time; a candidate below half the best coarse score
  /// never came within the verdict's ambiguity ratio after refinement.
  int max_fine_hypotheses = 12;
  double fine_score_ratio = 0.5;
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
  /// find one: with 5% stray points in the scan, straight-drift scans had a single
  /// hypothesis, 36-101 m off, and were localized. Those four became ambiguous; over 108
  /// sections with 5% outliers, gravity-aligned, answers localized > 1 m off fell 17 -> 13
  /// (the rest are twins whose true copy no search finds). On the twin and straight presets
  /// p50 rose 56 ms (6-DoF) and 180 ms (gravity-aligned); it costs nothing where no fit is
  /// weak.
  std::vector<double> slide_probe_m = {2.5, 7.5};
  /// Hypotheses closer than this after ICP are one (m, deg).
  double merge_translation = 0.5;
  double merge_rotation_deg = 5.0;
  /// A gravity-aligned claim is refused when the refined pose tilts the scan more (deg).
  double max_gravity_tilt_deg = 3.0;
  /// With gravity_aligned every ICP holds the scan's z axis up to this standard deviation
  /// (deg; 0: free tilt), as the sender's IMU levelled it. An iPad sees a strip of wall 5 m
  /// deep and little floor or roof: its roll and pitch are what its geometry fixes worst.
  /// Point-to-plane ICP started at the true pose of curved_drift s2's three iPad sections
  /// settles 0.2-0.5 deg off against maps of 0.5, 0.25 and 0.15 m voxels alike, its VLP-16
  /// and ZEB-REVO sections within 0.1 deg, so a finer map does not help; the IMU does. On
  /// the iPad sections of five feature presets (seeds 1-3, Localizer seeds 1-2: 90, levelled
  /// by the bench with a 0.1 deg error) correct answers were 65 (off), 77 (0.2), 73 (0.5),
  /// those localized outside 0.1 m / 0.5 deg 14, 3, 5, none wrong by more than 1 m. VLP-16
  /// and ZEB-REVO sections (42) and negatives (14) did not change. Those figures predate
  /// `icp_fine_kernel`: much of that 0.2-0.5 deg was dust, which the kernel now discounts.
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
  VerificationConfig verification;
  VerdictConfig verdict;
};

}  // namespace adit::localize
