// The real Jinchuan mine through the real binaries: `adit-map pack` packs the mine's map
// twice (byte-identical), adit-server serves it, and pieces of a real handheld recording
// (cut as tests/data/jinchuan_pieces.json specifies; truth from Open3D ICP per piece, made by
// bench/real/jinchuan_pieces.py) are uploaded in their own frames as 6-DoF queries. Each must
// be localized within 0.3 m and 2 degrees of its truth.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "adit/io/read.hpp"
#include "adit/io/write.hpp"
#include "http_client.hpp"
#include "run_command.hpp"
#include "server_process.hpp"

using namespace adit;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kData = ADIT_SHARED_DATA;
// A local transverse Mercator grid near the mine (38.5 N, 102.2 E): the map cloud's
// coordinates are a local mine grid with no recorded CRS.
const char* kCrs = "tm:lat0=38.5,lon0=102.2,k=1,x0=0,y0=0,ellps=GRS80";

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Eigen::Isometry3d matrix(const json& m) {
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m.at(static_cast<std::size_t>(4 * r + c)).get<double>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = M.topLeftCorner<3, 3>();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

// The spec's crop: recording points whose map-frame position lies within radius_m of the
// centre horizontally, moved into the piece's own frame.
PointCloud cut_piece(const PointCloud& recording, const Eigen::Isometry3d& T_map_recording,
                     const json& piece) {
  const Eigen::Vector2d c(piece["centre_map"][0].get<double>(),
                          piece["centre_map"][1].get<double>());
  const double r = piece["radius_m"].get<double>();
  const Eigen::Isometry3d T_piece_recording = matrix(piece["T_piece_recording"]);
  PointCloud out;
  for (std::size_t i = 0; i < recording.size(); ++i) {
    const Eigen::Vector3d p = recording.absolute(i);
    if (((T_map_recording * p).head<2>() - c).squaredNorm() <= r * r)
      out.points.push_back((T_piece_recording * p).cast<float>());
  }
  return out;
}

class JinchuanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ =
        new fs::path(fs::temp_directory_path() / ("adit-jinchuan-" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    std::ifstream in(fs::path(ADIT_SOURCE_DIR) / "tests/data/jinchuan_pieces.json");
    spec_ = new json(json::parse(in));
    for (const char* name : {"a.adm", "b.adm"}) {
      const auto r =
          test::run_command({std::string(ADIT_BINARY_DIR) + "/map_tools/adit-map", "pack",
                             (kData / spec_->at("map").get<std::string>()).string(), "--crs", kCrs,
                             "-o", (*dir_ / name).string()},
                            300);
      ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    }
    server_ = new test::ServerProcess(
        {"--map", "jinchuan=" + (*dir_ / "a.adm").string(), "--workers", "2"}, 120);
  }
  static void TearDownTestSuite() {
    if (server_) {
      EXPECT_EQ(server_->terminate(60), 0) << server_->output();
    }
    delete server_;
    fs::remove_all(*dir_);
    delete dir_;
    delete spec_;
  }

  static fs::path* dir_;
  static json* spec_;
  static test::ServerProcess* server_;
};

fs::path* JinchuanTest::dir_ = nullptr;
json* JinchuanTest::spec_ = nullptr;
test::ServerProcess* JinchuanTest::server_ = nullptr;

}  // namespace

TEST_F(JinchuanTest, PackingTwiceGivesTheSameBytes) {
  const std::string a = read_bytes(*dir_ / "a.adm"), b = read_bytes(*dir_ / "b.adm");
  ASSERT_GT(a.size(), 1'000'000u);
  EXPECT_TRUE(a == b) << "two packs of the same map differ";
}

TEST_F(JinchuanTest, PackageRecordsTheMeasuredSurface) {
  const auto r = test::http_request(server_->port(), "GET", "/v1/maps/jinchuan");
  ASSERT_EQ(r.status, 200) << r.body;
  const auto info = test::run_command({std::string(ADIT_BINARY_DIR) + "/map_tools/adit-map",
                                       "inspect", "--json", (*dir_ / "a.adm").string()});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const json surface = json::parse(info.out)["header"]["build"]["surface"];
  // A handheld SLAM map ~0.25 m apart with a few centimetres of scatter (the data's README).
  EXPECT_GT(surface["input_spacing_m"].get<double>(), 0.05);
  EXPECT_LT(surface["input_spacing_m"].get<double>(), 0.4);
  EXPECT_GT(surface["noise_m"].get<double>(), 0.005);
  EXPECT_LT(surface["noise_m"].get<double>(), 0.15);
}

TEST_F(JinchuanTest, CalibrationPiecesLocalizeWithinTolerance) {
  const io::ReadResult rec = io::read_cloud(kData / spec_->at("recording").get<std::string>());
  ASSERT_EQ(rec.cloud.size(), spec_->at("recording_points").get<std::size_t>());
  const Eigen::Isometry3d T_map_recording = matrix(spec_->at("T_map_recording_crop"));
  ASSERT_GE(spec_->at("pieces").size(), 3u);
  for (const json& piece : spec_->at("pieces")) {
    const std::string id = piece["id"].get<std::string>();
    SCOPED_TRACE(id);
    const PointCloud cloud = cut_piece(rec.cloud, T_map_recording, piece);
    ASSERT_EQ(cloud.size(), piece["points"].get<std::size_t>());
    const fs::path file = *dir_ / (id + ".pcd");
    io::write_cloud(file, cloud, io::Format::pcd);
    const auto r =
        test::http_request(server_->port(), "POST", "/v1/maps/jinchuan/localize?timeout_ms=120000",
                           read_bytes(file), "application/octet-stream");
    ASSERT_EQ(r.status, 200) << r.body;
    const json j = r.json();
    ASSERT_TRUE(j["localized"].get<bool>()) << j["reason"] << ": " << j["detail"];
    const Eigen::Isometry3d truth = matrix(piece["T_map_piece"]);  // map cloud = grid
    const json& p = j["pose_crs"];
    const Eigen::Vector3d grid(p["easting"].get<double>(), p["northing"].get<double>(),
                               p["height"].get<double>());
    Eigen::Matrix3d R;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) R(a, b) = j["pose_map"]["matrix"][a][b].get<double>();
    const double dt = (grid - truth.translation()).norm();
    const double dr = Eigen::AngleAxisd(truth.linear().transpose() * R).angle() * 180 / M_PI;
    EXPECT_LT(dt, 0.3) << "quality " << j["quality"].dump();
    EXPECT_LT(dr, 2.0);
    std::printf("[ jinchuan ] %s: %.3f m, %.2f deg, band %.3f m, scan noise %.3f m\n", id.c_str(),
                dt, dr, j["quality"]["measured"]["band_m"].get<double>(),
                j["quality"]["measured"]["scan_noise_m"].get<double>());
  }
}
