// The handler in process, with a test double for localization: routing, parsing,
// status codes, headers and JSON shapes, each response checked against /openapi.json.

#include <gtest/gtest.h>

#include <set>

#include "fake_maps.hpp"
#include "handler.hpp"
#include "openapi.hpp"
#include "request_builders.hpp"
#include "schema_check.hpp"

using namespace adit;
using adit::test::make_request;
using adit::test::multipart_body;
using adit::test::multipart_type;
using nlohmann::json;
using verb = server::http::verb;

namespace {

struct Checked {
  int status = 0;
  json body;
  server::Response res;
};

class HandlerTest : public ::testing::Test {
 protected:
  HandlerTest() {
    maps_.add(test::fake_map("demo"));
    maps_.add(test::fake_map("other"));
  }

  // Sends a request and checks the response against the OpenAPI document: the route,
  // method and status are documented and the body validates against its schema.
  Checked send(verb method, const std::string& target, const std::string& body = "",
               const std::string& type = "", const std::map<std::string, std::string>& headers = {},
               const std::string& route = "") {
    server::Handler handler(maps_, metrics_, config_);
    Checked c;
    c.res = handler.handle(make_request(method, target, body, type, headers));
    c.status = static_cast<int>(c.res.result_int());
    const std::string media(c.res[server::http::field::content_type]);
    if (media == "application/json" || media == "application/problem+json") {
      c.body = json::parse(c.res.body());
    }
    if (!route.empty()) {
      const json schema = test::response_schema(
          server::openapi_document(), route,
          std::string(server::http::to_string(method)) == "GET" ? "get" : "post", c.status, media);
      EXPECT_FALSE(schema.is_null())
          << route << " " << c.status << " " << media << " is not in /openapi.json";
      if (!schema.is_null() && !c.body.is_null()) {
        const auto errors = test::validate(c.body, schema, server::openapi_document());
        EXPECT_TRUE(errors.empty()) << route << " " << c.status << ": " << errors.front();
      }
    }
    return c;
  }

  server::MapRegistry maps_;
  server::Metrics metrics_;
  server::HandlerConfig config_;
};

const std::string kLocalize = "/v1/maps/{map}/localize";

}  // namespace

TEST_F(HandlerTest, HealthReadyAndDocuments) {
  auto h = send(verb::get, "/healthz", "", "", {}, "/healthz");
  EXPECT_EQ(h.status, 200);
  EXPECT_EQ(h.body["status"], "ok");
  auto r = send(verb::get, "/readyz", "", "", {}, "/readyz");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body["maps"], json::array({"demo", "other"}));
  auto o = send(verb::get, "/openapi.json", "", "", {}, "/openapi.json");
  EXPECT_EQ(o.status, 200);
  EXPECT_EQ(o.body["openapi"], "3.0.3");
  auto m = send(verb::get, "/metrics", "", "", {}, "/metrics");
  EXPECT_EQ(m.status, 200);
  EXPECT_NE(m.res.body().find("adit_compute_queue_length"), std::string::npos);
  EXPECT_NE(m.res.body().find("adit_http_requests_in_flight"), std::string::npos);
}

TEST_F(HandlerTest, NotReadyWithoutMaps) {
  server::MapRegistry none;
  server::Handler handler(none, metrics_, config_);
  const auto res = handler.handle(make_request(verb::get, "/readyz"));
  EXPECT_EQ(res.result_int(), 503u);
  const auto schema = test::response_schema(server::openapi_document(), "/readyz", "get", 503,
                                            "application/problem+json");
  ASSERT_FALSE(schema.is_null());
  EXPECT_TRUE(test::validate(json::parse(res.body()), schema, server::openapi_document()).empty());
}

TEST_F(HandlerTest, ListsAndDescribesMaps) {
  auto l = send(verb::get, "/v1/maps", "", "", {}, "/v1/maps");
  EXPECT_EQ(l.status, 200);
  ASSERT_EQ(l.body["maps"].size(), 2u);
  EXPECT_EQ(l.body["maps"][0]["name"], "demo");
  EXPECT_EQ(l.body["maps"][0]["version"], "sha256:aaaaaaaademo");
  auto d = send(verb::get, "/v1/maps/other", "", "", {}, "/v1/maps/{map}");
  EXPECT_EQ(d.status, 200);
  EXPECT_EQ(d.body["name"], "other");
  EXPECT_EQ(d.body["crs"]["code"], "EPSG:5186");
  EXPECT_EQ(d.res["X-Adit-Map-Version"], "sha256:aaaaaaaaother");
}

TEST_F(HandlerTest, UnknownMapsRoutesAndMethods) {
  auto u = send(verb::get, "/v1/maps/nosuch", "", "", {}, "/v1/maps/{map}");
  EXPECT_EQ(u.status, 404);
  EXPECT_NE(u.body["detail"].get<std::string>().find("nosuch"), std::string::npos);
  EXPECT_NE(u.body["detail"].get<std::string>().find("demo"), std::string::npos);
  auto ul = send(verb::post, "/v1/maps/nosuch/localize", test::xyz_scan(20), "", {}, kLocalize);
  EXPECT_EQ(ul.status, 404);
  EXPECT_EQ(send(verb::get, "/nothing/here").status, 404);
  EXPECT_EQ(send(verb::get, "/v1/maps/demo/elsewhere").status, 404);
  auto m = send(verb::get, "/v1/maps/demo/localize", "", "", {}, "");
  EXPECT_EQ(m.status, 405);
  EXPECT_EQ(m.res[server::http::field::allow], "POST");
  EXPECT_EQ(m.body["map"], "demo");
  EXPECT_EQ(send(verb::post, "/healthz", "x", "", {}, "").status, 405);
  EXPECT_EQ(send(verb::delete_, "/v1/maps", "", "", {}, "").status, 405);
}

TEST_F(HandlerTest, LocalizesRawUpload) {
  auto c = send(verb::post, "/v1/maps/demo/localize", test::xyz_scan(21, 1.0),
                "application/octet-stream", {}, kLocalize);
  ASSERT_EQ(c.status, 200) << c.res.body();
  EXPECT_EQ(c.body["map"], "demo");
  EXPECT_EQ(c.body["map_version"], "sha256:aaaaaaaademo");
  EXPECT_EQ(c.res["X-Adit-Map"], "demo");
  EXPECT_TRUE(c.body["localized"].get<bool>());
  EXPECT_TRUE(c.body["reason"].is_null());
  EXPECT_NEAR(c.body["pose_map"]["position"][0].get<double>(), 2.0, 1e-6);  // centroid x
  EXPECT_NEAR(c.body["pose_map"]["position"][1].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(c.body["pose_map"]["matrix"][0][3].get<double>(), 2.0, 1e-6);  // row-major
  EXPECT_NEAR(c.body["pose_map"]["matrix"][3][3].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(c.body["pose_map"]["quaternion_xyzw"][3].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(c.body["pose_crs"]["easting"].get<double>(), 200002.0, 1e-6);
  EXPECT_EQ(c.body["quality"]["covariance"].size(), 6u);
  EXPECT_TRUE(c.body["quality"]["covariance"][5][5].is_null());  // unbounded yaw
  EXPECT_EQ(c.body["quality"]["degenerate_directions"], json::array({"yaw"}));
  EXPECT_EQ(c.body["hypotheses"].size(), 5u);  // LocalizeOptions default
  EXPECT_FALSE(c.body.contains("trajectory_crs"));
  const auto& t = c.body["timing_ms"];
  EXPECT_DOUBLE_EQ(t["features"].get<double>(), 1.5);
  EXPECT_NEAR(t["total"].get<double>(), 4.0 + t["queue"].get<double>() + t["decode"].get<double>(),
              1e-9);
  // A missing Content-Type is taken as octet-stream.
  EXPECT_EQ(send(verb::post, "/v1/maps/demo/localize", test::xyz_scan(12)).status, 200);
}

TEST_F(HandlerTest, QueryOptionsReachTheLocalizer) {
  auto c = send(verb::post,
                "/v1/maps/demo/localize?gravity_aligned=true&max_hypotheses=2&prior=1,2,3,17.5",
                test::xyz_scan(12), "application/octet-stream", {}, kLocalize);
  ASSERT_EQ(c.status, 200);
  EXPECT_EQ(c.body["detail"], "gravity_aligned");
  EXPECT_EQ(c.body["hypotheses"].size(), 2u);
  EXPECT_DOUBLE_EQ(c.body["pose_crs"]["heading_grid_deg"].get<double>(), 17.5);
  auto n = send(verb::post, "/v1/maps/demo/localize", test::xyz_scan(5), "application/octet-stream",
                {}, kLocalize);
  ASSERT_EQ(n.status, 200);
  EXPECT_FALSE(n.body["localized"].get<bool>());
  EXPECT_EQ(n.body["reason"], "too_few_points");
}

TEST_F(HandlerTest, MultipartWithTrajectoryAndOptions) {
  const std::string tum =
      "# t x y z qx qy qz qw\n0.0 0 0 0 0 0 0 1\n0.5 1 0 0 0 0 0 1\n1.0 2 0 0 0 0 0.7071068 "
      "0.7071068\n";
  const std::string body = multipart_body(
      "b0undary", {{"scan", test::xyz_scan(15), "scan.xyz"},
                   {"trajectory", tum, "traj.tum"},
                   {"options", R"({"gravity_aligned": true, "max_hypotheses": 1})", ""}});
  auto c =
      send(verb::post, "/v1/maps/demo/localize", body, multipart_type("b0undary"), {}, kLocalize);
  ASSERT_EQ(c.status, 200) << c.res.body();
  EXPECT_EQ(c.body["detail"], "gravity_aligned");
  EXPECT_EQ(c.body["hypotheses"].size(), 1u);
  ASSERT_EQ(c.body["trajectory_crs"].size(), 3u);
  EXPECT_DOUBLE_EQ(c.body["trajectory_crs"][1]["t"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(c.body["pose_latest_crs"]["t"].get<double>(), 1.0);
  // Trajectory pose 2 is 2 m along x from the scan pose (centroid x = 0.7).
  EXPECT_NEAR(c.body["trajectory_crs"][2]["pose_map"]["position"][0].get<double>(), 2.7, 1e-6);
}

TEST_F(HandlerTest, MalformedRequestsAre400) {
  const std::string scan = test::xyz_scan(12);
  const auto mp = [&](const std::vector<test::Part>& parts) {
    return send(verb::post, "/v1/maps/demo/localize", multipart_body("bb", parts),
                multipart_type("bb"), {}, kLocalize);
  };
  auto bad_json = mp({{"scan", scan, ""}, {"options", "{\"gravity_aligned\": tru", ""}});
  EXPECT_EQ(bad_json.status, 400);
  EXPECT_NE(bad_json.body["detail"].get<std::string>().find("options"), std::string::npos);
  EXPECT_EQ(bad_json.body["map"], "demo");
  EXPECT_EQ(bad_json.body["map_version"], "sha256:aaaaaaaademo");
  EXPECT_EQ(mp({{"options", "{}", ""}}).status, 400);                            // no scan
  EXPECT_EQ(mp({{"scan", scan, ""}, {"scan", scan, ""}}).status, 400);           // two scans
  EXPECT_EQ(mp({{"scan", scan, ""}, {"extra", "x", ""}}).status, 400);           // unknown part
  EXPECT_EQ(mp({{"scan", scan, ""}, {"trajectory", "0 1 2", ""}}).status, 400);  // bad TUM
  EXPECT_EQ(mp({{"scan", scan, ""}, {"trajectory", "# nothing\n", ""}}).status, 400);
  // A truncated multipart body (closing delimiter lost).
  std::string cut = multipart_body("bb", {{"scan", scan, ""}});
  cut.resize(cut.size() - 12);
  EXPECT_EQ(
      send(verb::post, "/v1/maps/demo/localize", cut, multipart_type("bb"), {}, kLocalize).status,
      400);
  EXPECT_EQ(
      send(verb::post, "/v1/maps/demo/localize", scan, "multipart/form-data", {}, kLocalize).status,
      400);  // no boundary
  EXPECT_EQ(send(verb::post, "/v1/maps/demo/localize?max_hypotheses=lots", scan,
                 "application/octet-stream", {}, kLocalize)
                .status,
            400);
  EXPECT_EQ(
      send(verb::post, "/v1/maps/demo/localize", "", "application/octet-stream", {}, kLocalize)
          .status,
      400);
}

TEST_F(HandlerTest, FormatsAndUnusableScans) {
  auto wrong_type =
      send(verb::post, "/v1/maps/demo/localize", test::xyz_scan(12), "text/plain", {}, kLocalize);
  EXPECT_EQ(wrong_type.status, 415);
  EXPECT_NE(wrong_type.body["detail"].get<std::string>().find("application/octet-stream"),
            std::string::npos);
  auto laz = send(verb::post, "/v1/maps/demo/localize?format=laz", test::xyz_scan(12),
                  "application/octet-stream", {}, kLocalize);
  EXPECT_EQ(laz.status, 415);
  EXPECT_NE(laz.body["detail"].get<std::string>().find("LAS"), std::string::npos);
  std::string e57 = "ASTM-E57";
  e57.resize(1024, '\0');
  auto e =
      send(verb::post, "/v1/maps/demo/localize", e57, "application/octet-stream", {}, kLocalize);
  EXPECT_EQ(e.status, 415);
  EXPECT_NE(e.body["detail"].get<std::string>().find("E57"), std::string::npos);
  std::string junk(600, '\0');
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<char>((i * 131) % 251);
  EXPECT_EQ(
      send(verb::post, "/v1/maps/demo/localize", junk, "application/octet-stream", {}, kLocalize)
          .status,
      415);
  auto few = send(verb::post, "/v1/maps/demo/localize", test::xyz_scan(2),
                  "application/octet-stream", {}, kLocalize);
  EXPECT_EQ(few.status, 422);
  EXPECT_NE(few.body["detail"].get<std::string>().find("2 points"), std::string::npos);
  EXPECT_EQ(few.res["X-Adit-Map"], "demo");
}

TEST_F(HandlerTest, BearerTokenOnEveryRouteButHealthz) {
  config_.token = "s3cret";
  EXPECT_EQ(send(verb::get, "/healthz", "", "", {}, "/healthz").status, 200);
  auto no = send(verb::get, "/v1/maps", "", "", {}, "/v1/maps");
  EXPECT_EQ(no.status, 401);
  EXPECT_EQ(no.res[server::http::field::www_authenticate], "Bearer realm=\"adit\"");
  EXPECT_EQ(
      send(verb::get, "/v1/maps", "", "", {{"Authorization", "Bearer wrong"}}, "/v1/maps").status,
      401);
  EXPECT_EQ(send(verb::get, "/metrics", "", "", {{"Authorization", "Bearer s3cretX"}}).status, 401);
  EXPECT_EQ(send(verb::get, "/metrics", "", "", {{"Authorization", "Basic s3cret"}}).status, 401);
  EXPECT_EQ(send(verb::get, "/metrics", "", "", {{"Authorization", "bearer s3cret"}}).status, 200);
  EXPECT_EQ(
      send(verb::post, "/v1/maps/demo/localize", test::xyz_scan(12), "", {}, kLocalize).status,
      401);
  EXPECT_EQ(
      send(verb::get, "/v1/maps", "", "", {{"Authorization", "Bearer s3cret"}}, "/v1/maps").status,
      200);
  EXPECT_EQ(send(verb::post, "/v1/maps/demo/localize", test::xyz_scan(12), "",
                 {{"Authorization", "Bearer s3cret"}}, kLocalize)
                .status,
            200);
}

TEST_F(HandlerTest, BusyResponseHasRetryAfter) {
  config_.retry_after_s = 7;
  server::Handler handler(maps_, metrics_, config_);
  auto routed = handler.route(make_request(verb::post, "/v1/maps/demo/localize", test::xyz_scan(12),
                                           "application/octet-stream"));
  ASSERT_FALSE(routed.response.has_value());  // localization is a job for the pool
  ASSERT_TRUE(static_cast<bool>(routed.job));
  const auto res = handler.busy(routed, 4);
  EXPECT_EQ(res.result_int(), 503u);
  EXPECT_EQ(res[server::http::field::retry_after], "7");
  const json body = json::parse(res.body());
  EXPECT_EQ(body["map"], "demo");
  const auto schema = test::response_schema(server::openapi_document(), kLocalize, "post", 503,
                                            "application/problem+json");
  EXPECT_TRUE(test::validate(body, schema, server::openapi_document()).empty());
}

TEST(OpenApi, DocumentIsConsistent) {
  const json& doc = server::openapi_document();
  const std::set<std::string> routes{"/v1/maps/{map}/localize",
                                     "/v1/maps",
                                     "/v1/maps/{map}",
                                     "/healthz",
                                     "/readyz",
                                     "/metrics",
                                     "/openapi.json",
                                     "/v1/maps/{map}/cloud",
                                     "/v1/maps/{map}/provenance",
                                     "/v1/decode",
                                     "/",
                                     "/ui/{file}",
                                     "/vendor/three/{path}"};
  std::set<std::string> documented;
  for (const auto& [path, item] : doc["paths"].items()) documented.insert(path);
  EXPECT_EQ(documented, routes);
  // Every $ref resolves.
  std::function<void(const json&)> walk = [&](const json& j) {
    if (j.is_object()) {
      if (j.contains("$ref")) {
        const std::string ref = j["$ref"].get<std::string>();
        EXPECT_NO_THROW((void)doc.at(json::json_pointer(ref.substr(1)))) << ref;
      }
      for (const auto& [k, v] : j.items()) walk(v);
    } else if (j.is_array()) {
      for (const auto& v : j) walk(v);
    }
  };
  walk(doc);
  // The validator itself rejects what it should.
  const json schema = doc["components"]["schemas"]["PoseMap"];
  EXPECT_FALSE(test::validate(json{{"position", {1, 2}}}, schema, doc).empty());
  EXPECT_FALSE(
      test::validate(json{{"position", {1, 2, 3}},
                          {"quaternion_xyzw", {0, 0, 0, 1}},
                          {"matrix", {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, "x", 1}}}},
                     schema, doc)
          .empty());
  EXPECT_TRUE(
      test::validate(json{{"position", {1, 2, 3}},
                          {"quaternion_xyzw", {0, 0, 0, 1}},
                          {"matrix", {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}},
                     schema, doc)
          .empty());
}
