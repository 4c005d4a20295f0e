// adit-map info through the real binary: what it prints, its JSON, its exit codes.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace fs = std::filesystem;
using adit::test::run_command;

namespace {

const std::string kAditMap = std::string(ADIT_BINARY_DIR) + "/map_tools/adit-map";
const std::string kReal = ADIT_SHARED_DATA;

fs::path temp_file(const std::string& name, const std::string& content) {
  const fs::path dir = fs::temp_directory_path() / "adit_test_cli";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

}  // namespace

TEST(MapInfo, PrintsFormatCountBoundsForRealScans) {
  const auto r = run_command(
      {kAditMap, "info", kReal + "/pcl_room/room_scan1.pcd", kReal + "/small_gicp/source.ply"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("pcd (binary_compressed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ply (binary_little_endian"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("points      112586"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("read time"), std::string::npos);
}

TEST(MapInfo, JsonCarriesDoublePrecisionBoundsOfUtmTerrain) {
  const auto r = run_command({kAditMap, "info", "--json", kReal + "/pcl_terrain/samp11-utm.pcd"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 1u);
  const auto& f = j[0];
  EXPECT_EQ(f["format"], "pcd");
  EXPECT_GT(f["points"].get<long>(), 1000);
  // UTM 32U northings are near 5.4e6 m: the bounds must be reported at that magnitude.
  EXPECT_GT(f["bounds"]["min"][1].get<double>(), 5.0e6);
  EXPECT_LT(f["bounds"]["max"][1].get<double>(), 6.0e6);
}

TEST(MapInfo, BadFileFailsWithMessageButOtherFilesStillPrint) {
  const auto bad = temp_file("garbage.bin", std::string("\x01\x02\x03\xff\xfe\x00\x10", 7));
  const auto good = temp_file("good.xyz", "x y z\n1 2 3\n4 5 6\n");
  const auto r = run_command({kAditMap, "info", bad.string(), good.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("garbage.bin"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unrecognised format"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("good.xyz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("points      2"), std::string::npos) << r.out;
}

TEST(MapInfo, LazIsRefusedWithWhatToDo) {
  std::string las(400, '\0');
  las.replace(0, 4, "LASF");
  las[104] = static_cast<char>(0x83);
  const auto laz = temp_file("scan.laz", las);
  const auto r = run_command({kAditMap, "info", laz.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("LAZ"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Decompress it to LAS"), std::string::npos) << r.err;
}

TEST(MapInfo, UsageErrorsExitTwo) {
  EXPECT_EQ(run_command({kAditMap, "info"}).exit_code, 2);
  EXPECT_EQ(run_command({kAditMap, "no-such-command"}).exit_code, 2);
  const auto missing = run_command({kAditMap, "info", "/nonexistent/file.las"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("/nonexistent/file.las"), std::string::npos) << missing.err;
  const auto help = run_command({kAditMap, "info", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--format"), std::string::npos);
}
