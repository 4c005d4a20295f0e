// The web viewer's server side in process: the binary cloud format, the cloud,
// provenance and decode routes, the static files (page compiled in, three.js from a
// root directory), and that each documented response matches /openapi.json.

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "fake_maps.hpp"
#include "handler.hpp"
#include "map_cloud.hpp"
#include "openapi.hpp"
#include "request_builders.hpp"
#include "schema_check.hpp"
#include "viewer_assets.hpp"

using namespace adit;
using adit::test::make_request;
using nlohmann::json;
using verb = server::http::verb;

namespace {

const Eigen::Vector3d kOrigin(424165.0, 4110216.0, 221.0);

std::vector<Eigen::Vector3f> grid_points(int n) {
  std::vector<Eigen::Vector3f> p;
  for (int i = 0; i < n; ++i) p.emplace_back(0.5f * i, -0.25f * i, 0.125f * (i % 7));
  return p;
}

std::string media_of(const server::Response& res) {
  const std::string type(res[server::http::field::content_type]);
  return type.substr(0, type.find(';'));
}

// A response checked against the OpenAPI document (route, method, status, media type,
// and the JSON body's schema).
void expect_documented(const server::Response& res, const std::string& route,
                       const std::string& method) {
  const std::string media = media_of(res);
  const int status = static_cast<int>(res.result_int());
  const json schema =
      test::response_schema(server::openapi_document(), route, method, status, media);
  ASSERT_FALSE(schema.is_null()) << route << " " << status << " " << media << " undocumented";
  if (media == "application/json" || media == "application/problem+json") {
    const auto errors = test::validate(json::parse(res.body()), schema, server::openapi_document());
    EXPECT_TRUE(errors.empty()) << route << " " << status << ": " << errors.front();
  }
}

class ViewerRoutes : public ::testing::Test {
 protected:
  ViewerRoutes() : points_(grid_points(1000)) {
    server::MapEntry e = test::fake_map("demo");
    e.cloud = server::MapPoints{kOrigin, points_, nullptr};
    e.info["provenance"] = json::parse(R"({
      "tool": "adit-map 0.1.0", "inputs": [{"file": "map_grid.las", "points": 1000}],
      "georef": {"model": "similarity",
                 "rms": {"fit_3d": 0.02, "fit_horizontal": 0.015, "fit_vertical": 0.01,
                         "leave_one_out_3d": 0.03, "check_3d": null},
                 "points": [
                   {"id": "GCP01", "role": "control", "outlier": false,
                    "residual": {"dE": 0.01, "dN": -0.02, "dH": 0.005, "d3d": 0.0229},
                    "leave_one_out": {"dE": 0.012, "dN": -0.025, "dH": 0.006, "d3d": 0.0284}},
                   {"id": "GCP02", "role": "check", "outlier": false,
                    "residual": {"dE": -0.03, "dN": 0.0, "dH": 0.01, "d3d": 0.0316},
                    "leave_one_out": null}]}})");
    maps_.add(std::move(e));
    maps_.add(test::fake_map("bare"));  // no points, no provenance
    three_root_ = std::filesystem::temp_directory_path() /
                  ("adit_viewer_three_" + std::to_string(::getpid()));
    std::filesystem::create_directories(three_root_ / "build");
    std::ofstream(three_root_ / "build" / "three.module.js") << "export const REVISION = '111';\n";
    std::ofstream(three_root_ / "build" / "notes.txt") << "not served\n";
    config_.viewer.three_root = three_root_;
  }
  ~ViewerRoutes() override { std::filesystem::remove_all(three_root_); }

  server::Response send(verb method, const std::string& target, const std::string& body = "",
                        const std::string& type = "",
                        const std::map<std::string, std::string>& headers = {}) {
    server::Handler handler(maps_, metrics_, config_);
    return handler.handle(make_request(method, target, body, type, headers));
  }

  std::vector<Eigen::Vector3f> points_;
  server::MapRegistry maps_;
  server::Metrics metrics_;
  server::HandlerConfig config_;
  std::filesystem::path three_root_;
};

}  // namespace

TEST(CloudFormat, RoundTripsEveryPointWithTheDoubleOrigin) {
  const auto pts = grid_points(37);
  const std::string bytes = server::encode_cloud(kOrigin, pts, 1000);
  ASSERT_EQ(bytes.size(), server::kCloudHeaderBytes + 12 * pts.size());
  EXPECT_EQ(bytes.substr(0, 8), "ADITPTS1");
  const auto c = server::decode_cloud(bytes);
  EXPECT_EQ(c.origin, kOrigin);  // bit-exact: doubles, not floats
  EXPECT_EQ(c.total, 37u);
  ASSERT_EQ(c.points.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(c.points[i], pts[i]) << i;
}

TEST(CloudFormat, DecimatesToEvenlySpacedPicks) {
  const auto pts = grid_points(1000);
  const auto c = server::decode_cloud(server::encode_cloud(kOrigin, pts, 100));
  EXPECT_EQ(c.total, 1000u);
  ASSERT_EQ(c.points.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) EXPECT_EQ(c.points[i], pts[10 * i]) << i;
  // Non-divisible sizes keep the first point and never run past the end.
  const auto d = server::decode_cloud(server::encode_cloud(kOrigin, pts, 333));
  ASSERT_EQ(d.points.size(), 333u);
  EXPECT_EQ(d.points.front(), pts.front());
  EXPECT_EQ(d.points.back(), pts[332 * 1000 / 333]);
}

TEST(CloudFormat, RefusesBadInput) {
  const auto pts = grid_points(5);
  EXPECT_THROW((void)server::encode_cloud(kOrigin, pts, 0), std::invalid_argument);
  std::string bytes = server::encode_cloud(kOrigin, pts, 10);
  EXPECT_THROW((void)server::decode_cloud(bytes.substr(0, 39)), std::invalid_argument);
  EXPECT_THROW((void)server::decode_cloud(bytes.substr(0, bytes.size() - 1)),
               std::invalid_argument);
  bytes[0] = 'X';
  EXPECT_THROW((void)server::decode_cloud(bytes), std::invalid_argument);
  const auto empty = server::decode_cloud(server::encode_cloud(kOrigin, {}, 10));
  EXPECT_TRUE(empty.points.empty());
}

TEST_F(ViewerRoutes, MapCloudIsDecimatedBinaryInTheMapFrame) {
  const auto res = send(verb::get, "/v1/maps/demo/cloud?max_points=50");
  ASSERT_EQ(res.result_int(), 200u) << res.body();
  EXPECT_EQ(media_of(res), "application/x-adit-cloud");
  EXPECT_EQ(res["X-Adit-Map"], "demo");
  expect_documented(res, "/v1/maps/{map}/cloud", "get");
  const auto c = server::decode_cloud(res.body());
  EXPECT_EQ(c.origin, kOrigin);
  EXPECT_EQ(c.total, 1000u);
  ASSERT_EQ(c.points.size(), 50u);
  EXPECT_EQ(c.points[1], points_[20]);
  // Without max_points: the default (300000) keeps all 1000.
  EXPECT_EQ(server::decode_cloud(send(verb::get, "/v1/maps/demo/cloud").body()).points.size(),
            1000u);
}

TEST_F(ViewerRoutes, MapCloudRefusesBadQueriesAndEmptyMaps) {
  for (const std::string q : {"max_points=0", "max_points=abc", "max_points=2000001", "step=2"}) {
    const auto res = send(verb::get, "/v1/maps/demo/cloud?" + q);
    EXPECT_EQ(res.result_int(), 400u) << q;
    expect_documented(res, "/v1/maps/{map}/cloud", "get");
  }
  const auto bare = send(verb::get, "/v1/maps/bare/cloud");
  EXPECT_EQ(bare.result_int(), 404u);
  EXPECT_NE(bare.body().find("no points"), std::string::npos);
  EXPECT_EQ(send(verb::get, "/v1/maps/nope/cloud").result_int(), 404u);
  EXPECT_EQ(send(verb::post, "/v1/maps/demo/cloud", "x").result_int(), 405u);
  EXPECT_EQ(send(verb::get, "/v1/maps/demo/cloudy").result_int(), 404u);
}

TEST_F(ViewerRoutes, ProvenanceFlattensTheGroundControlResiduals) {
  const auto res = send(verb::get, "/v1/maps/demo/provenance");
  ASSERT_EQ(res.result_int(), 200u) << res.body();
  expect_documented(res, "/v1/maps/{map}/provenance", "get");
  const json j = json::parse(res.body());
  EXPECT_EQ(j["map"], "demo");
  EXPECT_EQ(j["provenance"]["tool"], "adit-map 0.1.0");
  ASSERT_EQ(j["control_points"].size(), 2u);
  const json& a = j["control_points"][0];
  EXPECT_EQ(a["id"], "GCP01");
  EXPECT_EQ(a["role"], "control");
  EXPECT_DOUBLE_EQ(a["dN"].get<double>(), -0.02);
  EXPECT_DOUBLE_EQ(a["loo_d3d"].get<double>(), 0.0284);
  EXPECT_EQ(j["control_points"][1]["role"], "check");
  EXPECT_TRUE(j["control_points"][1]["loo_d3d"].is_null());
  EXPECT_DOUBLE_EQ(j["georef_rms"]["fit_3d"].get<double>(), 0.02);

  const auto bare = send(verb::get, "/v1/maps/bare/provenance");
  ASSERT_EQ(bare.result_int(), 200u);
  expect_documented(bare, "/v1/maps/{map}/provenance", "get");
  const json b = json::parse(bare.body());
  EXPECT_TRUE(b["control_points"].empty());
  EXPECT_TRUE(b["georef_rms"].is_null());
}

TEST_F(ViewerRoutes, DecodeReturnsTheScanInItsOwnFrame) {
  // Absolute coordinates far from zero: the reply must carry them in the double origin.
  const std::string scan =
      "424207.5 4110253.25 230.75\n424208.5 4110254.25 231.75\n"
      "424209.5 4110255.25 232.75\n";
  const auto res = send(verb::post, "/v1/decode?format=xyz", scan, "application/octet-stream");
  ASSERT_EQ(res.result_int(), 200u) << res.body();
  expect_documented(res, "/v1/decode", "post");
  const auto c = server::decode_cloud(res.body());
  ASSERT_EQ(c.points.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d p = c.origin + c.points[static_cast<std::size_t>(i)].cast<double>();
    EXPECT_NEAR(p.x(), 424207.5 + i, 1e-3);
    EXPECT_NEAR(p.y(), 4110253.25 + i, 1e-3);
    EXPECT_NEAR(p.z(), 230.75 + i, 1e-3);
  }
  const auto two = server::decode_cloud(
      send(verb::post, "/v1/decode?max_points=2", scan, "application/octet-stream").body());
  EXPECT_EQ(two.points.size(), 2u);
  EXPECT_EQ(two.total, 3u);
}

TEST_F(ViewerRoutes, DecodeRefusesWhatItCannotRead) {
  const auto check = [&](const server::Response& res, unsigned status) {
    EXPECT_EQ(res.result_int(), status) << res.body();
    expect_documented(res, "/v1/decode", "post");
  };
  check(send(verb::post, "/v1/decode", "", "application/octet-stream"), 400);
  check(send(verb::post, "/v1/decode", "1 2 3\n", "text/plain"), 415);
  check(send(verb::post, "/v1/decode?format=potato", "1 2 3\n"), 400);
  check(send(verb::post, "/v1/decode?format=laz", "LASF garbage"), 415);
  check(send(verb::post, "/v1/decode", std::string("\x01\x02\x03\xff\xfe", 5)), 415);
  EXPECT_EQ(send(verb::get, "/v1/decode").result_int(), 405u);
}

TEST_F(ViewerRoutes, PageIsServedFromTheBinaryWithAStrictPolicy) {
  const auto res = send(verb::get, "/");
  ASSERT_EQ(res.result_int(), 200u);
  expect_documented(res, "/", "get");
  EXPECT_EQ(media_of(res), "text/html");
  EXPECT_NE(res.body().find("/ui/viewer.js"), std::string::npos);
  const std::string csp(res["Content-Security-Policy"]);
  EXPECT_NE(csp.find("default-src 'self'"), std::string::npos);
  EXPECT_NE(csp.find("connect-src 'self'"), std::string::npos);
  const auto js = send(verb::get, "/ui/viewer.js");
  ASSERT_EQ(js.result_int(), 200u);
  expect_documented(js, "/ui/{file}", "get");
  EXPECT_EQ(media_of(js), "text/javascript");
  const auto missing = send(verb::get, "/ui/nothing.js");
  EXPECT_EQ(missing.result_int(), 404u);
  expect_documented(missing, "/ui/{file}", "get");
  EXPECT_EQ(send(verb::post, "/", "x").result_int(), 405u);
}

TEST_F(ViewerRoutes, ThreeJsComesFromTheRootOnlyAsJsFiles) {
  const auto res = send(verb::get, "/vendor/three/build/three.module.js");
  ASSERT_EQ(res.result_int(), 200u) << res.body();
  expect_documented(res, "/vendor/three/{path}", "get");
  EXPECT_EQ(res.body(), "export const REVISION = '111';\n");
  for (const std::string p :
       {"/vendor/three/build/notes.txt", "/vendor/three/../three.module.js",
        "/vendor/three/build/../build/three.module.js", "/vendor/three/.hidden.js",
        "/vendor/three//build/three.module.js", "/vendor/three/build/missing.js"}) {
    const auto r = send(verb::get, p);
    EXPECT_EQ(r.result_int(), 404u) << p;
    expect_documented(r, "/vendor/three/{path}", "get");
  }
  config_.viewer.three_root = three_root_ / "nowhere";
  const auto gone = send(verb::get, "/vendor/three/build/three.module.js");
  EXPECT_EQ(gone.result_int(), 404u);
  EXPECT_NE(gone.body().find("libjs-three"), std::string::npos);
  // The server's own folders are not revealed to a client.
  EXPECT_EQ(gone.body().find(three_root_.string()), std::string::npos) << gone.body();
}

TEST_F(ViewerRoutes, StaticFilesArePublicButMapDataNeedsTheToken) {
  config_.token = "s3cret";
  EXPECT_EQ(send(verb::get, "/").result_int(), 200u);
  EXPECT_EQ(send(verb::get, "/ui/viewer.css").result_int(), 200u);
  EXPECT_EQ(send(verb::get, "/vendor/three/build/three.module.js").result_int(), 200u);
  EXPECT_EQ(send(verb::get, "/v1/maps/demo/cloud").result_int(), 401u);
  EXPECT_EQ(send(verb::get, "/v1/maps/demo/provenance").result_int(), 401u);
  EXPECT_EQ(send(verb::post, "/v1/decode", "1 2 3\n").result_int(), 401u);
  EXPECT_EQ(send(verb::get, "/v1/maps/demo/cloud", "", "", {{"Authorization", "Bearer s3cret"}})
                .result_int(),
            200u);
}

// The page is complete: every /ui/ file the HTML names and every module a script imports
// is compiled in, and every three.js file it imports exists in Debian's libjs-three.
TEST(ViewerAssets, EveryReferencedFileExists) {
  std::set<std::string> names;
  for (const auto& a : server::embedded_assets()) names.insert(std::string(a.name));
  for (const char* required : {"index.html", "viewer.js", "viewer.css", "provenance.html",
                               "provenance.js", "api.js", "scene.js", "linalg.js"}) {
    EXPECT_TRUE(names.count(required)) << required;
  }
  const std::regex ui_ref(R"re("/ui/([A-Za-z0-9_.-]+))re");
  const std::regex import_ref(R"re(from '([^']+)')re");
  const server::ViewerConfig debian;
  int imports = 0;
  for (const auto& a : server::embedded_assets()) {
    const std::string text(a.bytes);
    for (std::sregex_iterator it(text.begin(), text.end(), ui_ref), end; it != end; ++it) {
      EXPECT_TRUE(names.count((*it)[1])) << a.name << " names /ui/" << (*it)[1];
    }
    for (std::sregex_iterator it(text.begin(), text.end(), import_ref), end; it != end; ++it) {
      const std::string target = (*it)[1];
      ++imports;
      if (target.rfind("./", 0) == 0) {
        EXPECT_TRUE(names.count(target.substr(2))) << a.name << " imports " << target;
      } else {
        ASSERT_EQ(target.rfind("/vendor/three/", 0), 0u) << a.name << " imports " << target;
        EXPECT_TRUE(std::filesystem::exists(debian.three_root / target.substr(14)))
            << target << " (install libjs-three)";
      }
    }
  }
  EXPECT_GE(imports, 6);
}
