// The real adit-server binary with a real map package and the real Localizer: the
// package is built here (map::build_map) from a synthetic T-junction of arched drifts in
// EPSG:5186 grid coordinates; scans are cut from the same surfaces, moved into their own
// frame by a known T_map_scan, and uploaded in every supported format. A scan is either
// localized within 0.1 m and 0.5 degrees of the truth or not localized at all (never a
// confident wrong pose); a scan of somewhere else is not localized; concurrent requests
// give the results of sequential ones; every response validates against /openapi.json.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <random>
#include <sstream>

#include "adit/io/write.hpp"
#include "adit/map/build.hpp"
#include "adit/map/package.hpp"
#include "http_client.hpp"
#include "openapi.hpp"
#include "request_builders.hpp"
#include "result_json.hpp"
#include "schema_check.hpp"
#include "server_process.hpp"

using namespace adit;
using nlohmann::json;

namespace {

const Eigen::Vector3d kGridOrigin(200000.0, 600000.0, 50.0);

// Points on the walls, flat floor and arched roof of a 4 m wide drift along a segment (in
// local metres), spacing `step`, with 1 cm of deterministic noise.
void add_drift(std::vector<Eigen::Vector3d>& out, const Eigen::Vector2d& a,
               const Eigen::Vector2d& b, double step, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  const Eigen::Vector2d d = (b - a).normalized();
  const Eigen::Vector2d n(-d.y(), d.x());
  const double len = (b - a).norm();
  for (double s = 0; s <= len; s += step) {
    const Eigen::Vector2d c = a + s * d;
    for (double u = -2.0; u <= 2.0; u += step) {
      const Eigen::Vector2d side_l = c + 2.0 * n, side_r = c - 2.0 * n, across = c + u * n;
      const double h = (u + 2.0) * 0.875;               // 0..3.5 m up the walls
      const double arch = 3.5 + 0.5 * (1 - u * u / 4);  // the roof rises to 4 m mid-drift
      out.emplace_back(side_l.x(), side_l.y(), h + noise(rng));
      out.emplace_back(side_r.x(), side_r.y(), h + noise(rng));
      out.emplace_back(across.x(), across.y(), 0.0 + noise(rng));
      out.emplace_back(across.x(), across.y(), arch + noise(rng));
    }
  }
}

std::vector<Eigen::Vector3d> junction_surfaces() {
  std::mt19937 rng(7);
  std::vector<Eigen::Vector3d> pts;
  add_drift(pts, {0, 0}, {40, 0}, 0.1, rng);    // main drift along x
  add_drift(pts, {22, 2}, {22, 20}, 0.1, rng);  // branch to the north at x = 22
  add_drift(pts, {8, -2}, {14, -9}, 0.1, rng);  // a slanted niche to the south-east
  // A pillar-like block in the main drift, so that the junction is not symmetric. (The
  // arched roof keeps the drifts from fitting themselves upside down: with a flat roof a
  // 6-DoF search rightly finds that flipped pose as good as the true one.)
  for (double z = 0; z <= 3.5; z += 0.1) {
    for (double t = 0; t < 1.0; t += 0.1) {
      pts.emplace_back(30 + t, 1.0, z);
      pts.emplace_back(30 + t, 1.6, z);
    }
  }
  return pts;
}

PointCloud grid_cloud(const std::vector<Eigen::Vector3d>& local) {
  PointCloud c;
  c.origin = kGridOrigin;
  for (const auto& p : local) c.points.push_back(p.cast<float>());
  return c;
}

struct Scan {
  PointCloud cloud;               // in the scan's own frame
  Eigen::Isometry3d T_grid_scan;  // truth, absolute grid
};

// The surfaces within `radius` of `centre` (local metres), seen from a frame at
// `centre` turned by `yaw_deg`.
Scan cut_scan(const std::vector<Eigen::Vector3d>& local, const Eigen::Vector3d& centre,
              double radius, double yaw_deg) {
  Scan s;
  s.T_grid_scan = Eigen::Isometry3d::Identity();
  s.T_grid_scan.linear() =
      Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.T_grid_scan.translation() = kGridOrigin + centre;
  const Eigen::Isometry3d T_scan_local = [&] {
    Eigen::Isometry3d T = s.T_grid_scan;
    T.translation() = centre;
    return T.inverse();
  }();
  for (const auto& p : local) {
    if ((p - centre).head<2>().norm() <= radius) {
      s.cloud.points.push_back((T_scan_local * p).cast<float>());
    }
  }
  return s;
}

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class RealMapTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("adit-real-map-" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    surfaces_ = new std::vector<Eigen::Vector3d>(junction_surfaces());
    const map::MapContents contents =
        map::build_map(grid_cloud(*surfaces_), Trajectory{}, "EPSG:5186");
    map::write_package(*dir_ / "junction.adm", contents);
    server_ = new test::ServerProcess({"--map", "junction=" + (*dir_ / "junction.adm").string(),
                                       "--workers", "2", "--queue", "16"},
                                      120);
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->terminate(60), 0) << server_->output();
    delete server_;
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete surfaces_;
  }

  static test::HttpReply post(const std::string& query, const std::string& body) {
    return test::http_request(server_->port(), "POST", "/v1/maps/junction/localize" + query, body,
                              "application/octet-stream");
  }
  static void expect_valid(const test::HttpReply& r, const std::string& route,
                           const std::string& method) {
    const json& doc = server::openapi_document();
    const json schema =
        test::response_schema(doc, route, method, r.status, r.header("content-type"));
    ASSERT_FALSE(schema.is_null()) << route << " " << r.status;
    const auto errors = test::validate(r.json(), schema, doc);
    EXPECT_TRUE(errors.empty()) << errors.front();
  }
  // Localized within 0.1 m and 0.5 degrees, or not localized; never confidently wrong.
  static bool check_pose(const json& r, const Scan& scan, const std::string& what) {
    if (!r["localized"].get<bool>()) return false;
    const json& p = r["pose_crs"];
    const Eigen::Vector3d got(p["easting"].get<double>(), p["northing"].get<double>(),
                              p["height"].get<double>());
    const Eigen::Vector3d truth = scan.T_grid_scan.translation();
    EXPECT_LT((got - truth).norm(), 0.1)
        << what << ": localized " << (got - truth).norm() << " m from the truth; truth E "
        << truth.x() << " N " << truth.y() << " H " << truth.z() << "; answer " << p.dump()
        << "; pose_map " << r["pose_map"].dump() << "; detail " << r["detail"]
        << "; ambiguity_ratio " << r["ambiguity_ratio"] << "; quality " << r["quality"].dump();
    const Eigen::Vector3d x_axis = scan.T_grid_scan.linear().col(0);
    const double heading = std::fmod(std::atan2(x_axis.x(), x_axis.y()) * 180 / M_PI + 360, 360);
    double dh = std::fabs(p["heading_grid_deg"].get<double>() - heading);
    dh = std::min(dh, 360 - dh);
    EXPECT_LT(dh, 0.5) << what << ": heading off by " << dh << " deg";
    return true;
  }

  static std::filesystem::path* dir_;
  static std::vector<Eigen::Vector3d>* surfaces_;
  static test::ServerProcess* server_;
};

std::filesystem::path* RealMapTest::dir_ = nullptr;
std::vector<Eigen::Vector3d>* RealMapTest::surfaces_ = nullptr;
test::ServerProcess* RealMapTest::server_ = nullptr;

}  // namespace

TEST_F(RealMapTest, DescribesThePackage) {
  const auto r = test::http_request(server_->port(), "GET", "/v1/maps/junction");
  ASSERT_EQ(r.status, 200) << r.body;
  expect_valid(r, "/v1/maps/{map}", "get");
  const json j = r.json();
  EXPECT_EQ(j["crs"]["code"], "EPSG:5186");
  EXPECT_EQ(j["version"].get<std::string>().size(), 8u);  // CRC-32C, hex
  EXPECT_EQ(r.header("x-adit-map-version"), j["version"].get<std::string>());
  // The map frame's origin is the cloud's box centre in whole metres.
  EXPECT_NEAR(j["origin"][0].get<double>(), kGridOrigin.x() + 20, 1.0);
  EXPECT_GT(j["counts"]["points"].get<int>(), 1000);
  const auto ready = test::http_request(server_->port(), "GET", "/readyz");
  EXPECT_EQ(ready.status, 200);
  EXPECT_EQ(ready.json()["maps"], json::array({"junction"}));
}

TEST_F(RealMapTest, EveryUploadFormatLocalizesOrAbstains) {
  const Scan scan = cut_scan(*surfaces_, {24, 0, 1.5}, 9.0, 35.0);
  ASSERT_GT(scan.cloud.size(), 5000u);
  int localized = 0, not_localized = 0;
  for (const auto& [ext, format] :
       std::vector<std::pair<std::string, io::Format>>{{"pcd", io::Format::pcd},
                                                       {"ply", io::Format::ply},
                                                       {"las", io::Format::las},
                                                       {"xyz", io::Format::xyz}}) {
    const auto file = *dir_ / ("scan." + ext);
    io::write_cloud(file, scan.cloud, format);
    const auto r = post("?timeout_ms=60000", read_bytes(file));
    ASSERT_EQ(r.status, 200) << ext << ": " << r.body;
    expect_valid(r, "/v1/maps/{map}/localize", "post");
    const json j = r.json();
    EXPECT_EQ(j["map"], "junction");
    EXPECT_EQ(j["map_version"], r.header("x-adit-map-version"));
    EXPECT_GT(j["timing_ms"]["total"].get<double>(), 0.0);
    (check_pose(j, scan, ext) ? localized : not_localized)++;
  }
  std::printf("[ real map ] junction scan: %d localized, %d not localized (of 4 formats)\n",
              localized, not_localized);
  EXPECT_GT(localized, 0) << "no upload format localized the junction scan";
}

TEST_F(RealMapTest, ConcurrentRequestsMatchSequentialOnes) {
  const Scan a = cut_scan(*surfaces_, {22, 0, 1.5}, 9.0, 35.0);
  const Scan b = cut_scan(*surfaces_, {12, -2, 1.5}, 8.0, -70.0);
  const auto file_a = *dir_ / "a.pcd", file_b = *dir_ / "b.pcd";
  io::write_cloud(file_a, a.cloud, io::Format::pcd);
  io::write_cloud(file_b, b.cloud, io::Format::pcd);
  const std::string body_a = read_bytes(file_a), body_b = read_bytes(file_b);
  const auto strip = [](json j) {
    j.erase("timing_ms");
    return j;
  };
  const json seq_a = strip(post("", body_a).json()), seq_b = strip(post("", body_b).json());
  std::vector<std::future<test::HttpReply>> futures;
  for (int i = 0; i < 8; ++i) {
    futures.push_back(
        std::async(std::launch::async, [&, i] { return post("", i % 2 ? body_b : body_a); }));
  }
  for (int i = 0; i < 8; ++i) {
    const auto r = futures[static_cast<std::size_t>(i)].get();
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(strip(r.json()), i % 2 ? seq_b : seq_a) << "request " << i;
  }
}

TEST_F(RealMapTest, LocalizerSettingsComeFromTheConfigFiles) {
  // --config's [localizer] section, then --localizer-config over it: min_points from the
  // first is overridden by the second, whose verdict.min_score (above the score the defaults
  // give this scan) refuses a scan that the defaults localize.
  const Scan scan = cut_scan(*surfaces_, {24, 0, 1.5}, 9.0, 35.0);
  const auto file = *dir_ / "settings.pcd";
  io::write_cloud(file, scan.cloud, io::Format::pcd);
  const std::string body = read_bytes(file);
  const json by_default = post("", body).json();
  ASSERT_TRUE(check_pose(by_default, scan, "defaults")) << by_default.dump();
  const double score = by_default["hypotheses"][0]["score"].get<double>();
  ASSERT_LT(score, 0.999);
  const auto config = *dir_ / "server.toml", localizer = *dir_ / "localizer.toml";
  std::ofstream(config) << "workers = 1\n[localizer]\nmin_points = 100000000\n";
  std::ofstream(localizer) << "min_points = 200\n[verdict]\nmin_score = "
                           << std::to_string((score + 1) / 2) << "\n";
  test::ServerProcess strict({"--map", "junction=" + (*dir_ / "junction.adm").string(), "--config",
                              config.string(), "--localizer-config", localizer.string()},
                             120);
  const auto r = test::http_request(strict.port(), "POST", "/v1/maps/junction/localize", body,
                                    "application/octet-stream");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_FALSE(r.json()["localized"].get<bool>()) << r.body;
  EXPECT_EQ(r.json()["reason"], "no_overlap") << r.body;
  EXPECT_EQ(strict.terminate(60), 0) << strict.output();
}

TEST_F(RealMapTest, LongTrajectoriesAreEchoedDecimatedAndFarOnesRefused) {
  // 100 000 poses (2.6 MB of TUM): the answer echoes at most 2000 of them, and says so.
  const Scan scan = cut_scan(*surfaces_, {24, 0, 1.5}, 9.0, 35.0);
  const auto file = *dir_ / "echo.pcd";
  io::write_cloud(file, scan.cloud, io::Format::pcd);
  std::string tum;
  const int n = 100000;
  for (int i = 0; i < n; ++i)
    tum += std::to_string(i * 0.001) + " " + std::to_string(i * 1e-6) + " 0 0 0 0 0 1\n";
  const auto send = [&](const std::string& trajectory) {
    return test::http_request(server_->port(), "POST", "/v1/maps/junction/localize",
                              test::multipart_body("bb", {{"scan", read_bytes(file), "echo.pcd"},
                                                          {"trajectory", trajectory, "echo.tum"}}),
                              "multipart/form-data; boundary=bb");
  };
  const auto r = send(tum);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 2000);
  expect_valid(r, "/v1/maps/{map}/localize", "post");
  const json j = r.json();
  ASSERT_TRUE(check_pose(j, scan, "long trajectory"));
  EXPECT_EQ(j["trajectory_poses"], n);
  const json& echoed = j["trajectory_crs"];
  EXPECT_LE(echoed.size(), 2000u);  // server::kMaxEchoedPoses, as documented in the API
  EXPECT_GT(echoed.size(), 1000u);
  const auto stride = j["trajectory_stride"].get<std::size_t>();
  EXPECT_NEAR(echoed[1]["t"].get<double>(), static_cast<double>(stride) * 0.001, 1e-9);
  EXPECT_NEAR(echoed.back()["t"].get<double>(), (n - 1) * 0.001, 1e-9);
  EXPECT_LT(r.body.size(), std::size_t{4} << 20);
  // A pose a thousand kilometres from the scan is not in the scan's frame: 422, named.
  const auto far = send("0 0 0 0 0 0 0 1\n1 1000000 0 0 0 0 0 1\n");
  EXPECT_EQ(far.status, 422) << far.body;
  EXPECT_NE(far.body.find("trajectory pose 1"), std::string::npos) << far.body;
}

TEST_F(RealMapTest, ScanFromElsewhereIsNotLocalized) {
  // A round chamber of 5 m radius with a domed roof: nothing like it is in the map.
  PointCloud chamber;
  for (double a = 0; a < 2 * M_PI; a += 0.02) {
    for (double z = 0; z <= 3.0; z += 0.1) {
      chamber.points.emplace_back(static_cast<float>(5 * std::cos(a)),
                                  static_cast<float>(5 * std::sin(a)), static_cast<float>(z));
    }
    for (double r = 0; r < 5; r += 0.1) {
      chamber.points.emplace_back(static_cast<float>(r * std::cos(a)),
                                  static_cast<float>(r * std::sin(a)),
                                  static_cast<float>(3.0 + 1.5 * (1 - (r / 5) * (r / 5))));
    }
  }
  const auto file = *dir_ / "chamber.ply";
  io::write_cloud(file, chamber, io::Format::ply);
  const auto r = post("", read_bytes(file));
  ASSERT_EQ(r.status, 200) << r.body;
  expect_valid(r, "/v1/maps/{map}/localize", "post");
  EXPECT_FALSE(r.json()["localized"].get<bool>()) << r.body;
  EXPECT_FALSE(r.json()["reason"].is_null());
}

TEST_F(RealMapTest, UnusableAndUnsupportedScans) {
  const auto few = post("", "1 2 3\n4 5 6\n7 8 9\n");
  EXPECT_EQ(few.status, 422) << few.body;
  expect_valid(few, "/v1/maps/{map}/localize", "post");
  EXPECT_EQ(few.json()["map"], "junction");
  const auto laz = post("?format=laz", "1 2 3\n");
  EXPECT_EQ(laz.status, 415);
  EXPECT_NE(laz.json()["detail"].get<std::string>().find("LAS"), std::string::npos);
}
