// The real `adit` client binary, against an in-process server with a localization test
// double (exit codes, output, uploads) and against the real adit-server binary.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "fake_maps.hpp"
#include "run_command.hpp"
#include "server.hpp"
#include "server_process.hpp"

using namespace adit;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

class ClientTest : public ::testing::Test {
 protected:
  ClientTest() {
    dir_ = std::filesystem::temp_directory_path() /
           ("adit-client-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    maps_.add(test::fake_map("demo"));
    server::ServerConfig config;
    config.io_threads = 1;
    config.handler.token = "";
    server_ = std::make_unique<server::Server>(maps_, config);
    port_ = server_->listen("127.0.0.1", 0).port();
    thread_ = std::thread([this] { server_->run(false); });
  }
  ~ClientTest() override {
    server_->stop();
    thread_.join();
    std::filesystem::remove_all(dir_);
  }
  std::string file(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  test::CommandResult adit(std::vector<std::string> args) {
    args.insert(args.begin(), test::client_binary());
    return test::run_command(args, 60);
  }

  std::filesystem::path dir_;
  server::MapRegistry maps_;
  std::unique_ptr<server::Server> server_;
  std::thread thread_;
  unsigned short port_ = 0;
};

}  // namespace

TEST_F(ClientTest, LocalizedPrintsThePoseAndExits0) {
  const auto scan = file("scan.xyz", test::xyz_scan(21, 1.0));
  const auto r = adit({"localize", "--server", url(), "--map", "demo", scan});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("localized   yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("E 200002.000  N 600002.000  H -1.000 m  (EPSG:5186"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("geographic"), std::string::npos);
  EXPECT_NE(r.out.find("version sha256:aaaaaaaademo"), std::string::npos);
  EXPECT_NE(r.out.find("yaw unbounded"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ambiguity   ratio 0.500"), std::string::npos) << r.out;
  // Not a terminal: plain progress lines, no bar.
  EXPECT_NE(r.err.find("sent"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
}

TEST_F(ClientTest, NotLocalizedExits3AndShowsTheReason) {
  const auto scan = file("few.xyz", test::xyz_scan(6));
  const auto r = adit({"localize", "--server", url(), "--map", "demo", scan});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("localized   NO (too_few_points)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("#1"), std::string::npos);  // candidates listed
}

TEST_F(ClientTest, JsonOutputFileAndOptions) {
  const auto scan = file("scan.xyz", test::xyz_scan(12));
  const auto out = (dir_ / "result.json").string();
  const auto r =
      adit({"localize", "--server", url(), "--map", "demo", scan, "--json", "-o", out,
            "--gravity-aligned", "--prior", "200000,600000,0,12.5", "--max-hypotheses", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const json printed = json::parse(r.out);
  EXPECT_EQ(printed["map"], "demo");
  EXPECT_EQ(printed["detail"], "gravity_aligned");
  EXPECT_DOUBLE_EQ(printed["pose_crs"]["heading_grid_deg"].get<double>(), 12.5);  // prior R
  EXPECT_EQ(printed["hypotheses"].size(), 2u);
  std::ifstream in(out);
  EXPECT_EQ(json::parse(in), printed);
}

TEST_F(ClientTest, TrajectoryGoesAsMultipart) {
  const auto scan = file("scan.xyz", test::xyz_scan(12));
  const auto traj = file("traj.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 3 0 0 0 0 0 1\n");
  const auto r = adit({"localize", "--server", url(), "--map", "demo", scan, "--trajectory", traj,
                       "--gravity-aligned", "--prior", "1,2,3,4", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["trajectory_crs"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["pose_latest_crs"]["t"].get<double>(), 2.0);
  EXPECT_EQ(j["detail"], "gravity_aligned");  // options part reached the localizer
  EXPECT_DOUBLE_EQ(j["pose_crs"]["heading_grid_deg"].get<double>(), 4.0);
  const auto text =
      adit({"localize", "--server", url(), "--map", "demo", scan, "--trajectory", traj});
  EXPECT_NE(text.out.find("latest pose (t 2.000 s, 3 trajectory poses)"), std::string::npos)
      << text.out;
}

TEST_F(ClientTest, InputAndRequestErrorsExit2) {
  const auto scan = file("scan.xyz", test::xyz_scan(12));
  const auto unknown = adit({"localize", "--server", url(), "--map", "nosuch", scan});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("404"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("no map named 'nosuch'"), std::string::npos) << unknown.err;
  const auto unusable =
      adit({"localize", "--server", url(), "--map", "demo", file("two.xyz", test::xyz_scan(2))});
  EXPECT_EQ(unusable.exit_code, 2);
  EXPECT_NE(unusable.err.find("422"), std::string::npos) << unusable.err;
  const auto laz = adit({"localize", "--server", url(), "--map", "demo", scan, "--format", "laz"});
  EXPECT_EQ(laz.exit_code, 2);
  EXPECT_NE(laz.err.find("415"), std::string::npos) << laz.err;
  const auto missing = adit({"localize", "--server", url(), "--map", "demo", "/no/such/scan.las"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no such file"), std::string::npos);
  const auto prior = adit({"localize", "--server", url(), "--map", "demo", scan, "--prior", "1,2"});
  EXPECT_EQ(prior.exit_code, 2);
  EXPECT_EQ(adit({"localize", "--server", url(), scan}).exit_code, 2);  // --map missing
  EXPECT_EQ(adit({}).exit_code, 2);
  EXPECT_EQ(adit({"maps", "--server", "ftp://x"}).exit_code, 2);
}

TEST_F(ClientTest, UnreachableServerExits1) {
  server_->stop();
  thread_.join();
  const auto scan = file("scan.xyz", test::xyz_scan(12));
  const auto r = adit({"localize", "--server", url(), "--map", "demo", scan});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("127.0.0.1:" + std::to_string(port_)), std::string::npos) << r.err;
  EXPECT_EQ(adit({"maps", "--server", url()}).exit_code, 1);
  // Restart so that the fixture's teardown has a server to stop.
  server_ = std::make_unique<server::Server>(maps_, server::ServerConfig{});
  server_->listen("127.0.0.1", 0);
  thread_ = std::thread([this] { server_->run(false); });
}

TEST_F(ClientTest, ListsMaps) {
  const auto r = adit({"maps", "--server", url()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("demo  version sha256:aaaaaaaademo  crs EPSG:5186"), std::string::npos)
      << r.out;
  const auto j = adit({"maps", "--server", url(), "--json"});
  EXPECT_EQ(json::parse(j.out)["maps"][0]["name"], "demo");
}

TEST(ClientWithServerBinary, ListsMapsAndUsesTheToken) {
  test::ServerProcess server({"--token", "t0ken"});
  const auto denied =
      test::run_command({test::client_binary(), "maps", "--server", server.url()}, 60);
  EXPECT_EQ(denied.exit_code, 2);
  EXPECT_NE(denied.err.find("401"), std::string::npos) << denied.err;
  const auto ok = test::run_command(
      {test::client_binary(), "maps", "--server", server.url(), "--token", "t0ken"}, 60);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("no maps loaded"), std::string::npos) << ok.out;
  const auto none = test::run_command(
      {test::client_binary(), "localize", "--server", server.url(), "--token", "t0ken", "--map",
       "demo", std::string(ADIT_SOURCE_DIR) + "/CMakeLists.txt"},
      60);
  EXPECT_EQ(none.exit_code, 2);  // 404: no such map
  EXPECT_EQ(server.terminate(), 0);
}
