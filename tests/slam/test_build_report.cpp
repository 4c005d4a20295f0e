#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "adit/slam/build.hpp"

namespace adit::slam {
namespace {

// The build report lists every verified loop candidate under accepted or rejected, with
// where it came from; place-recognition candidates carry their descriptor distance and
// ambiguity, rejected ones their reason.
TEST(BuildReport, LoopsNameTheirSourceAndRejectionsTheirReason) {
  BuildResult r;
  LoopResult by_rule;
  by_rule.candidate = {2, 40, 61.5, 3.2, LoopSource::distance_rule, 0.0};
  by_rule.accepted = true;
  by_rule.fitness = 0.8;
  LoopResult by_place;
  by_place.candidate = {5, 70, 120.0, 18.0, LoopSource::place_recognition, 0.042};
  by_place.ambiguity_ratio = 0.97;
  by_place.reason = "ambiguous: registration score ratio 0.97 > 0.90";
  r.mapping.loops = {by_rule, by_place};
  const auto j = nlohmann::json::parse(build_report_json(r));
  const auto& loops = j.at("loop_closures");
  EXPECT_EQ(loops.at("accepted_count"), 1);
  EXPECT_EQ(loops.at("rejected_count"), 1);
  const auto& a = loops.at("accepted").at(0);
  EXPECT_EQ(a.at("source"), "distance_rule");
  EXPECT_EQ(a.at("to"), 40);
  EXPECT_FALSE(a.contains("descriptor_distance"));
  EXPECT_FALSE(a.contains("reason"));
  const auto& b = loops.at("rejected").at(0);
  EXPECT_EQ(b.at("source"), "place_recognition");
  EXPECT_DOUBLE_EQ(b.at("descriptor_distance").get<double>(), 0.042);
  EXPECT_DOUBLE_EQ(b.at("ambiguity_ratio").get<double>(), 0.97);
  EXPECT_EQ(b.at("reason"), by_place.reason);
}

}  // namespace
}  // namespace adit::slam
