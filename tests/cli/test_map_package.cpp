// adit-map pack / inspect and adit-server through the real binaries, on a real scan packed
// as a map and on damaged copies of it: refused with a message naming the file and the
// problem, never a crash.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace fs = std::filesystem;
using adit::test::run_command;

namespace {

const std::string kAditMap = std::string(ADIT_BINARY_DIR) + "/map_tools/adit-map";
const std::string kServer = std::string(ADIT_BINARY_DIR) + "/server/adit-server";
const std::string kCloud = std::string(ADIT_SHARED_DATA) + "/small_gicp/target.ply";

fs::path dir() {
  const fs::path d = fs::temp_directory_path() / "adit_test_cli_package";
  fs::create_directories(d);
  return d;
}

std::vector<char> read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path write_copy(const std::string& name, const std::vector<char>& bytes) {
  const fs::path p = dir() / name;
  std::ofstream(p, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p;
}

class PackageCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = dir() / "small_gicp.adm";
    const auto r =
        run_command({kAditMap, "pack", kCloud, "--crs", "EPSG:32652", "-o", map_.string()}, 300);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static fs::path map_;
};
fs::path PackageCli::map_;

}  // namespace

TEST_F(PackageCli, InspectVerifiesEveryChecksumAndTheStoredIndex) {
  const auto r = run_command({kAditMap, "inspect", map_.string(), "--verify"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("EPSG:32652"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fpfh_index"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fpfh index  restored from the package"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("checksums match"), std::string::npos) << r.out;
}

TEST_F(PackageCli, DamagedPackagesAreRefusedByNameByEveryTool) {
  const auto bytes = read_all(map_);
  ASSERT_GT(bytes.size(), 4096u);
  auto flipped = bytes, version = bytes, magic = bytes;
  flipped[bytes.size() / 2] ^= 0x20;
  version[8] = 7;
  magic[0] = 'Z';
  struct Case {
    std::string name, expect;
    std::vector<char> bytes;
  };
  const std::vector<Case> cases{
      {"truncated.adm", "truncated", std::vector<char>(bytes.begin(), bytes.begin() + 3000)},
      {"flipped.adm", "checksum", flipped},
      {"version.adm", "format version 7", version},
      {"magic.adm", "not an Adit map package", magic},
      {"empty.adm", "", {}},
  };
  for (const auto& c : cases) {
    const fs::path p = write_copy(c.name, c.bytes);
    const auto inspect = run_command({kAditMap, "inspect", p.string()});
    EXPECT_GT(inspect.exit_code, 0) << c.name << ": " << inspect.err;  // an exit, not a signal
    EXPECT_NE(inspect.err.find(c.name), std::string::npos) << inspect.err;
    EXPECT_NE(inspect.err.find(c.expect), std::string::npos) << c.name << ": " << inspect.err;
    const auto verify = run_command({kAditMap, "inspect", p.string(), "--verify"});
    EXPECT_GT(verify.exit_code, 0) << c.name << ": " << verify.err;
    const auto server =
        run_command({kServer, "--map", "m=" + p.string(), "--listen", "127.0.0.1:0"}, 60);
    EXPECT_FALSE(server.timed_out) << c.name;
    EXPECT_GT(server.exit_code, 0) << c.name << ": " << server.err;
    EXPECT_NE(server.err.find(c.name), std::string::npos) << c.name << ": " << server.err;
    EXPECT_NE(server.err.find(c.expect), std::string::npos) << c.name << ": " << server.err;
  }
  // --verify names the damaged section and the whole-file checksum.
  const auto v = run_command({kAditMap, "inspect", (dir() / "flipped.adm").string(), "--verify"});
  EXPECT_NE(v.out.find("MISMATCH"), std::string::npos) << v.out;
}
