// The Localizer's settings table: every default is a value it accepts and reads back, and
// unknown names and bad values are refused with messages naming them.

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "adit/localize/settings.hpp"

using namespace adit::localize;

namespace {

std::string error_of(LocalizerConfig& c, const std::string& assignment) {
  try {
    apply_assignment(c, assignment);
  } catch (const SettingError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Settings, NamesAreUniqueAndFound) {
  std::set<std::string_view> names;
  for (const Setting& s : localizer_settings()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_EQ(find_setting(s.name), &s);
    EXPECT_FALSE(s.meaning.empty()) << s.name;
    EXPECT_FALSE(s.group.empty()) << s.name;
  }
  EXPECT_GT(names.size(), 100u);
  EXPECT_EQ(find_setting("no_such_setting"), nullptr);
}

TEST(Settings, EveryDefaultIsAcceptedAndReadsBack) {
  const LocalizerConfig defaults;
  for (const Setting& s : localizer_settings()) {
    SCOPED_TRACE(std::string(s.name));
    const std::string text = setting_value(defaults, s);
    LocalizerConfig c;
    EXPECT_NO_THROW(set_setting(c, s.name, {text})) << text << " " << setting_accepts(s);
    EXPECT_EQ(setting_value(c, s), text);
  }
}

TEST(Settings, AssignmentsReachTheirFields) {
  LocalizerConfig c;
  apply_assignment(c, "ransac.inlier_distance=1.75");
  EXPECT_EQ(c.ransac.inlier_distance, 1.75);
  apply_assignment(c, "fine.voxel_size = 0.25");
  EXPECT_EQ(c.fine.voxel_size, 0.25f);
  apply_assignment(c, "max_fine_hypotheses=7");
  EXPECT_EQ(c.max_fine_hypotheses, 7);
  apply_assignment(c, "widen_band=false");
  EXPECT_FALSE(c.widen_band);
  apply_assignment(c, "look_alikes.enabled=0");
  EXPECT_FALSE(c.look_alikes.enabled);
  apply_assignment(c, "icp_coarse_kernel=tukey");
  EXPECT_EQ(c.icp_coarse_kernel, adit::registration::RobustKernel::tukey);
  apply_assignment(c, "turn_probe_m=0.25, 2");
  EXPECT_EQ(c.turn_probe_m, (std::vector<double>{0.25, 2}));
  apply_assignment(c, "slide_probe_m=");
  EXPECT_TRUE(c.slide_probe_m.empty());
  apply_assignment(c, "verification.free_space.voxel=0.3");
  EXPECT_EQ(c.verification.free_space.voxel, 0.3);
  // A list as a TOML array arrives as one entry per element.
  set_setting(c, "turn_probe_m", {"0.5", "1"});
  EXPECT_EQ(c.turn_probe_m, (std::vector<double>{0.5, 1}));
}

TEST(Settings, UnknownNamesAndBadValuesAreRefusedByName) {
  LocalizerConfig c;
  const LocalizerConfig untouched;
  EXPECT_NE(error_of(c, "ransac.inlier_distanse=2")
                .find("unknown localizer setting "
                      "'ransac.inlier_distanse'"),
            std::string::npos);
  EXPECT_NE(error_of(c, "min_points").find("NAME=VALUE"), std::string::npos);
  for (const char* bad :
       {"min_points=0", "min_points=2.5", "min_points=1e12", "min_points=", "min_points=12x",
        "icp_fine_distance=nan", "icp_fine_distance=inf", "icp_fine_distance=-1",
        "icp_fine_distance=1,2", "widen_band=maybe", "icp_fine_kernel=gauss", "turn_probe_m=0.5,-1",
        "verdict.min_score=1.5", "ransac.num_threads=0"}) {
    const std::string e = error_of(c, bad);
    const std::string name = std::string(bad).substr(0, std::string(bad).find('='));
    EXPECT_NE(e.find("'" + name + "'"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("expected"), std::string::npos) << bad << ": " << e;
  }
  // Nothing was changed by the refused assignments.
  for (const Setting& s : localizer_settings())
    EXPECT_EQ(setting_value(c, s), setting_value(untouched, s)) << s.name;
  EXPECT_THROW(set_setting(c, "min_points", {"200", "300"}), SettingError);
}

TEST(Settings, EveryRangeFitsItsFieldsType) {
  // A range wider than the field would cast out of range (undefined) instead of refusing.
  for (const Setting& s : localizer_settings()) {
    LocalizerConfig c;
    const std::string top = setting_accepts(s).find("whole number") != std::string::npos
                                ? std::to_string(static_cast<long long>(s.max))
                                : "";
    if (top.empty()) continue;
    EXPECT_NO_THROW(set_setting(c, s.name, {top})) << s.name << " " << setting_accepts(s);
    EXPECT_EQ(setting_value(c, s), top) << s.name;
  }
}

TEST(Settings, RangesAreNamedInTheMessages) {
  const Setting* s = find_setting("verdict.min_score");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(setting_accepts(*s), "a number in [0, 1]");
  EXPECT_EQ(setting_accepts(*find_setting("widen_band")), "true or false");
  EXPECT_EQ(setting_accepts(*find_setting("min_points")), "a whole number in [1, 1000000000]");
}

TEST(Settings, ConfigurationDocIsGeneratedFromTheTable) {
  const std::string table = settings_markdown();
  for (const Setting& s : localizer_settings())
    EXPECT_NE(table.find("| `" + std::string(s.name) + "` |"), std::string::npos) << s.name;
  std::ifstream in(ADIT_SOURCE_DIR "/docs/configuration.md");
  ASSERT_TRUE(in) << "docs/configuration.md is missing";
  std::stringstream doc;
  doc << in.rdbuf();
  EXPECT_NE(doc.str().find(table), std::string::npos)
      << "docs/configuration.md is out of date: regenerate its table with "
         "scripts/gen-config-doc.sh";
}
