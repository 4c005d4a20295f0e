// adit-map align through the real binary, on a real outdoor pair with a reference transform.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "run_command.hpp"

using adit::test::run_command;

namespace {
const std::string kAditMap = std::string(ADIT_BINARY_DIR) + "/map_tools/adit-map";
const std::string kReal = ADIT_SHARED_DATA;
}  // namespace

TEST(MapAlign, RealOutdoorPairLandsOnItsReference) {
  const auto r = run_command(
      {kAditMap, "align", kReal + "/small_gicp/source.ply", kReal + "/small_gicp/target.ply",
       "--normal-radius", "1.5", "--fpfh-radius", "3", "--icp-voxel", "0.25", "--icp-normal-radius",
       "1.5", "--reference", kReal + "/small_gicp/T_target_source.txt"},
      600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double dt = 1e9, dr = 1e9;
  const auto at = r.out.find("vs reference");
  ASSERT_NE(at, std::string::npos) << r.out;
  ASSERT_EQ(std::sscanf(r.out.c_str() + at, "vs reference %lf m, %lf deg", &dt, &dr), 2) << r.out;
  // The reference itself came from registration and is good to a few cm (data README).
  EXPECT_LT(dt, 0.05) << r.out;
  EXPECT_LT(dr, 0.5) << r.out;
  EXPECT_NE(r.out.find("inlier RMSE"), std::string::npos);
}

TEST(MapAlign, MissingFileIsAUsageError) {
  const auto r =
      run_command({kAditMap, "align", "/nonexistent.ply", kReal + "/small_gicp/target.ply"});
  EXPECT_EQ(r.exit_code, 2);
}
