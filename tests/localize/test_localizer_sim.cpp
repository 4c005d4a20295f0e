// The Localizer on a simulated mine (CTest fixture: adit-map simulate + pack): every
// `localized: true` answer is within 0.1 m and 0.5 deg of the truth, at least one section
// localizes, and scans of drifts not in the map are refused. (Recall is measured by the
// benchmark suite, not asserted here.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "adit/io/read.hpp"
#include "adit/io/tum.hpp"
#include "adit/localize/localizer.hpp"
#include "adit/localize/localizer_config.hpp"
#include "adit/map/package.hpp"
#include "sim_sections.hpp"

namespace fs = std::filesystem;
using namespace adit;

namespace {

fs::path fixture_dir() {
  if (const char* e = std::getenv("ADIT_LOCALIZE_FIXTURE")) return e;
  return fs::path(ADIT_BINARY_DIR) / "testdata" / "localize";
}

class LocalizerSim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    package_ = std::make_shared<const map::MapPackage>(fixture_dir() / "map.adm");
    localizer_ = std::make_unique<localize::Localizer>(package_);
  }
  static void TearDownTestSuite() {
    localizer_.reset();
    package_.reset();
  }
  static std::shared_ptr<const map::MapPackage> package_;
  static std::unique_ptr<localize::Localizer> localizer_;
};
std::shared_ptr<const map::MapPackage> LocalizerSim::package_;
std::unique_ptr<localize::Localizer> LocalizerSim::localizer_;

}  // namespace

TEST_F(LocalizerSim, SectionsLocalizeOrAreHonestlyRefused) {
  const auto sections = test::read_sections(fixture_dir() / "scenario");
  int localized = 0, refused = 0, negatives = 0;
  for (const auto& s : sections) {
    SCOPED_TRACE(s.id);
    const auto cloud = io::read_cloud(s.cloud).cloud;
    const auto traj = io::read_tum(s.trajectory);
    // The scan's own frame is levelled only when its first pose is (vehicles, not tablets).
    const Eigen::Vector3d up = s.T_grid_scan.linear() * Eigen::Vector3d::UnitZ();
    const bool levelled = up.z() > std::cos(1.0 * M_PI / 180.0);
    for (const bool gravity : {false, true}) {
      localize::LocalizeOptions o;
      o.gravity_aligned = gravity;
      if (gravity && !levelled) {
        // A claimed-levelled scan that is not is never forced into 4 DoF: refused as unusable
        // when every fit tilts, or not localized when no fit survives at all (which of the two
        // depends on the hypotheses RANSAC draws over the package's randomized FPFH trees).
        try {
          const auto r = localizer_->localize(cloud, traj, o);
          EXPECT_FALSE(r.localized) << "a tilted scan claimed levelled was localized";
        } catch (const localize::UnusableInput& e) {
          EXPECT_NE(std::string(e.what()).find("tilt"), std::string::npos) << e.what();
        }
        continue;
      }
      const auto r = localizer_->localize(cloud, traj, o);
      for (const auto& st : r.timing) std::printf("  %s %.0f", st.stage.c_str(), st.ms);
      std::printf("\n");
      const auto [dt, dr] = test::grid_error(r.T_map_scan, package_->origin(), s.T_grid_scan);
      std::printf(
          "%-22s %-7s localized=%d reason=%-10s err %.3f m %.2f deg ratio %.2f "
          "score %.2f  %.0f ms\n",
          s.id.c_str(), gravity ? "4dof" : "6dof", r.localized,
          std::string(localize::reason_name(r.reason)).c_str(), dt, dr, r.ambiguity_ratio,
          r.hypotheses.empty() ? 0.0 : r.hypotheses[0].score, r.total_ms);
      if (!s.in_map) {
        ++negatives;
        EXPECT_FALSE(r.localized) << "a scan from a drift not in the map was localized";
        continue;
      }
      // Never a confident wrong answer; a refusal (any reason) is counted and printed.
      if (r.localized) {
        ++localized;
        EXPECT_LT(dt, 0.1);
        EXPECT_LT(dr, 0.5);
      } else {
        ++refused;
      }
    }
  }
  std::printf("in map: %d localized, %d refused; negatives: %d\n", localized, refused, negatives);
  EXPECT_GT(localized, 0) << "no section localized";
  EXPECT_GT(negatives, 0);
}

// The rematch that follows a `no_overlap` draws rematch_iterations_factor times the first
// search's samples: a first search of one sample finds nothing (on the three VLP-16
// sections of the benchmark's intersection s5, 72 of 72 with 24 RANSAC seeds), and the
// rematch's 50 000 find the pose.
TEST_F(LocalizerSim, TheRematchSamplesMoreWhenTheFirstSearchFoundNothing) {
  const auto sections = test::read_sections(fixture_dir() / "scenario");
  const auto s = std::find_if(sections.begin(), sections.end(),
                              [](const auto& x) { return x.in_map && x.sensor == "vlp16"; });
  ASSERT_NE(s, sections.end());
  const auto cloud = io::read_cloud(s->cloud).cloud;
  const auto traj = io::read_tum(s->trajectory);
  localize::LocalizerConfig c;
  c.ransac.min_iterations = 1;
  c.ransac.max_iterations = 1;
  c.drift_search.enabled = false;  // it could find the drift without RANSAC
  c.rematch_iterations_factor = 1;
  const auto once = localize::Localizer(package_, c).localize(cloud, traj, {});
  EXPECT_FALSE(once.localized);
  EXPECT_EQ(once.reason, localize::Reason::no_overlap);
  c.rematch_iterations_factor = 50'000;
  const auto again = localize::Localizer(package_, c).localize(cloud, traj, {});
  ASSERT_TRUE(again.localized) << again.detail;
  const auto [dt, dr] = test::grid_error(again.T_map_scan, package_->origin(), s->T_grid_scan);
  EXPECT_LT(dt, 0.1);
  EXPECT_LT(dr, 0.5);
  const auto stage = [](const localize::LocalizationResult& r, const std::string& name) {
    return std::any_of(r.timing.begin(), r.timing.end(),
                       [&](const auto& t) { return t.stage == name; });
  };
  EXPECT_TRUE(stage(once, "rematch"));
  EXPECT_TRUE(stage(again, "rematch"));
}
