// adit-map pack / inspect and adit-server through the real binaries, on a real scan packed
// as a map and on damaged copies of it: refused with a message naming the file and the
// problem, never a crash.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <thread>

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

namespace {

// Runs adit-map pack to `out` and kills it with SIGKILL after `delay` (or lets it finish).
void pack_and_kill(const fs::path& out, std::chrono::microseconds delay) {
  const std::vector<std::string> args{kAditMap,     "pack", kCloud,      "--crs",
                                      "EPSG:32652", "-o",   out.string()};
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

}  // namespace

TEST_F(PackageCli, KilledAtAnyMomentPackLeavesThePreviousPackageOrTheNewOne) {
  const fs::path out = dir() / "killed.adm";
  fs::copy_file(map_, out, fs::copy_options::overwrite_existing);
  const auto t0 = std::chrono::steady_clock::now();
  const auto full = run_command(
      {kAditMap, "pack", kCloud, "--crs", "EPSG:32652", "-o", (dir() / "timed.adm").string()}, 300);
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const auto duration =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0);
  for (int k = 0; k < 10; ++k) {  // from just after the start to just before the end
    SCOPED_TRACE("killed after " + std::to_string(k + 1) + "/11 of a pack");
    pack_and_kill(out, duration * (k + 1) / 11);
    const auto verify = run_command({kAditMap, "inspect", out.string(), "--verify"}, 120);
    EXPECT_EQ(verify.exit_code, 0) << verify.err;
    EXPECT_EQ(read_all(out), read_all(map_));  // packing is reproducible: old or new, same bytes
  }
}

TEST_F(PackageCli, AFileSizeLimitFailsPackWithAReasonAndKeepsThePreviousPackage) {
  const fs::path out = dir() / "limited.adm";
  fs::copy_file(map_, out, fs::copy_options::overwrite_existing);
  const auto r = run_command({"/usr/bin/prlimit", "--fsize=100000", kAditMap, "pack", kCloud,
                              "--crs", "EPSG:32652", "-o", out.string()},
                             300);
  EXPECT_GT(r.exit_code, 0) << "killed by a signal, or succeeded: " << r.exit_code;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_EQ(read_all(out), read_all(map_));
  std::size_t strays = 0;
  for (const auto& e : fs::directory_iterator(dir()))
    strays += e.path().filename().string().rfind(".limited.adm.tmp-", 0) == 0;
  EXPECT_EQ(strays, 0u);
}
