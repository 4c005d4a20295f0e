#include <gtest/gtest.h>

#include "problem.hpp"
#include "query.hpp"

using adit::server::apply_options_json;
using adit::server::apply_query;
using adit::server::HttpError;
using adit::server::LocalizeRequest;
using adit::server::parse_target;

namespace {

int status_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const HttpError& e) {
    return static_cast<int>(e.status());
  }
  return 0;
}

}  // namespace

TEST(Query, SplitsAndDecodesTargets) {
  const auto t = parse_target("/v1/maps/de%6Do/localize?prior=1%2C2,3,4&gravity_aligned&x=a+b");
  EXPECT_EQ(t.path, "/v1/maps/demo/localize");
  ASSERT_EQ(t.query.size(), 3u);
  EXPECT_EQ(t.query[0].first, "prior");
  EXPECT_EQ(t.query[0].second, "1,2,3,4");
  EXPECT_EQ(t.query[1].first, "gravity_aligned");
  EXPECT_EQ(t.query[1].second, "");
  EXPECT_EQ(t.query[2].second, "a b");
  EXPECT_EQ(status_of([] { parse_target("/a%zz"); }), 400);
  EXPECT_EQ(status_of([] { parse_target("/a%4"); }), 400);
  EXPECT_EQ(status_of([] { parse_target("/a%00b"); }), 400);
}

TEST(Query, AppliesLocalizeOptions) {
  LocalizeRequest r;
  apply_query({{"gravity_aligned", "true"},
               {"prior", "200100.5, 600200.25,-350,25"},
               {"max_hypotheses", "7"},
               {"timeout_ms", "1500"},
               {"seed", "42"},
               {"format", "PLY"},
               {"zone", "level-3"}},
              r);
  EXPECT_TRUE(r.options.gravity_aligned);
  ASSERT_TRUE(r.options.prior.has_value());
  EXPECT_DOUBLE_EQ(r.options.prior->grid.x(), 200100.5);
  EXPECT_DOUBLE_EQ(r.options.prior->grid.y(), 600200.25);
  EXPECT_DOUBLE_EQ(r.options.prior->grid.z(), -350);
  EXPECT_DOUBLE_EQ(r.options.prior->radius_m, 25);
  EXPECT_EQ(r.options.max_hypotheses, 7);
  EXPECT_EQ(r.options.timeout_ms, 1500);
  EXPECT_EQ(r.options.seed, 42u);
  EXPECT_EQ(r.options.zone, "level-3");
  ASSERT_TRUE(r.format.has_value());
  EXPECT_EQ(*r.format, adit::io::Format::ply);
}

TEST(Query, RefusesBadValuesWith400) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"gravity_aligned", "yes"}, {"prior", "1,2,3"},       {"prior", "1,2,3,4,5"},
      {"prior", "1,2,3,0"},       {"prior", "a,2,3,4"},     {"prior", "1,2,nan,4"},
      {"max_hypotheses", "0"},    {"max_hypotheses", "1x"}, {"timeout_ms", "-5"},
      {"timeout_ms", "99999999"}, {"format", "docx"},       {"seed", "-1"},
      {"colour", "red"},          {"tolerance_m", "0"},     {"zone", ""}};
  for (const auto& kv : bad) {
    LocalizeRequest r;
    EXPECT_EQ(status_of([&] { apply_query({kv}, r); }), 400) << kv.first << "=" << kv.second;
  }
}

TEST(Query, OptionsJson) {
  LocalizeRequest r;
  apply_options_json(
      R"({"gravity_aligned": true, "prior": [1, 2, 3, 4.5], "max_hypotheses": 3, "seed": 9})", r);
  EXPECT_TRUE(r.options.gravity_aligned);
  ASSERT_TRUE(r.options.prior.has_value());
  EXPECT_DOUBLE_EQ(r.options.prior->radius_m, 4.5);
  EXPECT_EQ(r.options.max_hypotheses, 3);
  EXPECT_EQ(r.options.seed, 9u);
  LocalizeRequest s;
  apply_options_json(R"({"prior": "10,20,30,40", "format": "xyz"})", s);
  EXPECT_DOUBLE_EQ(s.options.prior->grid.y(), 20);
  for (const char* text :
       {"{not json", "[1,2]", R"({"gravity_aligned": "true"})", R"({"prior": [1,2,3]})",
        R"({"max_hypotheses": 2.5})", R"({"unknown": 1})", R"({"zone": 5})", "",
        R"({"timeout_ms": 0})",
        // numbers beyond a double: json's out_of_range, not only parse_error
        R"({"prior": [1e400, 0, 0, 1]})", R"({"tolerance_m": -1e999})", R"({"seed": 1e400})"}) {
    LocalizeRequest t;
    EXPECT_EQ(status_of([&] { apply_options_json(text, t); }), 400) << text;
  }
}
