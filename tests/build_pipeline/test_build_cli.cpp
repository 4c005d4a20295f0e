// adit-map build through the real binary: help, and bad input (empty folder, an
// unreadable frame, a malformed IMU or control point file) -> a clear message naming the
// problem, a non-zero exit, no crash.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "run_command.hpp"

namespace {

namespace fs = std::filesystem;
using adit::test::run_command;

const std::string kAditMap = std::string(ADIT_BINARY_DIR) + "/map_tools/adit-map";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(ADIT_BINARY_DIR) / "testdata" / "build_cli" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// Two frames whose files are not point clouds, with valid timestamps.
fs::path garbage_frames(const std::string& name) {
  const fs::path dir = scratch(name);
  write(dir / "000000.pcd", "this is not a PCD file\n");
  write(dir / "000001.pcd", "nor is this\n");
  write(dir / "times.txt", "0.0\n0.1\n");
  return dir;
}

void expect_failure(const adit::test::CommandResult& r, const std::string& needle) {
  EXPECT_FALSE(r.timed_out);
  EXPECT_GT(r.exit_code, 0) << r.err;  // an exit code, not a signal
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
}

TEST(BuildCli, HelpNamesTheArguments) {
  const auto r = run_command({kAditMap, "build", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"frames", "--output", "--imu", "--gcps", "--format"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(BuildCli, EmptyFolderIsRefused) {
  const fs::path dir = scratch("empty");
  expect_failure(run_command({kAditMap, "build", dir.string(), "-o", (dir / "out").string()}),
                 "no frames");
  EXPECT_FALSE(fs::exists(dir / "out" / "map.las"));
}

TEST(BuildCli, MissingFolderIsAUsageError) {
  const auto r = run_command({kAditMap, "build", "/nonexistent/frames", "-o", "/tmp/x"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(BuildCli, UnreadableFrameIsNamed) {
  const fs::path dir = garbage_frames("garbage");
  expect_failure(run_command({kAditMap, "build", dir.string(), "-o", (dir / "out").string()}),
                 "000000.pcd");
}

TEST(BuildCli, MalformedImuIsNamed) {
  const fs::path dir = garbage_frames("bad_imu");
  write(dir / "imu.csv", "t,gx,gy,gz,ax,ay,az\n0.0,0,0,0,0,0,9.8\nzero,1,2\n");
  expect_failure(run_command({kAditMap, "build", dir.string(), "--imu", (dir / "imu.csv").string(),
                              "-o", (dir / "out").string()}),
                 "imu.csv line 3");
}

TEST(BuildCli, MalformedControlPointsAreNamed) {
  const fs::path dir = garbage_frames("bad_gcp");
  write(dir / "gcp.csv", "id,x,y,z,E,N,H\nA,1,2,3,4,5\n");
  expect_failure(run_command({kAditMap, "build", dir.string(), "--gcps", (dir / "gcp.csv").string(),
                              "-o", (dir / "out").string()}),
                 "gcp.csv");
  write(dir / "two.csv", "id,x,y,z,E,N,H\nA,1,2,3,400000,4000000,10\nB,5,2,3,400004,4000000,10\n");
  expect_failure(run_command({kAditMap, "build", dir.string(), "--gcps", (dir / "two.csv").string(),
                              "-o", (dir / "out").string()}),
                 "at least 3");
}

}  // namespace
