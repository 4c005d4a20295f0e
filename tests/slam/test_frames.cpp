#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "adit/io/read.hpp"
#include "adit/slam/frames.hpp"
#include "adit/slam/imu.hpp"

namespace adit::slam {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("adit_test_slam_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_bin(const fs::path& p, const std::vector<float>& v) {
  std::ofstream o(p, std::ios::binary);
  o.write(reinterpret_cast<const char*>(v.data()),
          static_cast<std::streamsize>(v.size() * sizeof(float)));
}

TEST(Frames, KittiBinWithTimesTxt) {
  const fs::path d = fresh_dir("kitti");
  write_bin(d / "000000.bin", {1, 2, 3, 0.5f, 4, 5, 6, 0.25f});
  write_bin(d / "000001.bin", {7, 8, 9, 1});
  std::ofstream(d / "times.txt") << "0.0\n0.1\n";
  const FrameList l = list_frames(d);
  ASSERT_EQ(l.files.size(), 2u);
  EXPECT_DOUBLE_EQ(l.times[1], 0.1);
  const PointCloud c = read_frame(l.files[0]);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FLOAT_EQ(c.points[1].z(), 6.0f);
  EXPECT_FLOAT_EQ(c.intensity[0], 0.5f);
  write_bin(d / "000002.bin", {1, 2, 3});  // 12 bytes: not a KITTI frame
  EXPECT_THROW(read_frame(d / "000002.bin"), io::ReadError);
  EXPECT_THROW(list_frames(d), std::runtime_error);  // 3 frames, 2 times
}

TEST(Frames, TimesFromFileNamesInNanoseconds) {
  const fs::path d = fresh_dir("names");
  write_bin(d / "1600000000100000000.bin", {1, 2, 3, 0});
  write_bin(d / "1600000000000000000.bin", {1, 2, 3, 0});
  const FrameList l = list_frames(d);
  ASSERT_EQ(l.times.size(), 2u);
  EXPECT_NEAR(l.times[1] - l.times[0], 0.1, 1e-6);
  EXPECT_EQ(l.time_source, "file names");
  write_bin(d / "frame.bin", {1, 2, 3, 0});
  EXPECT_THROW(list_frames(d), std::runtime_error);
}

TEST(Frames, ImuCsv) {
  const fs::path d = fresh_dir("imu");
  std::ofstream(d / "imu.csv")
      << "t,gx,gy,gz,ax,ay,az\n0,0,0,0.1,0,0,9.8\n0.5,0,0,0.1,0,0,9.8\n1,0,0,0.1,0,0,9.8\n";
  const auto s = read_imu_csv(d / "imu.csv");
  ASSERT_EQ(s.size(), 3u);
  const ImuIncrement inc =
      integrate_imu(s, 0.0, 1.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(Eigen::AngleAxisd(inc.R1).angle(), 0.1, 1e-9);
  EXPECT_NEAR(inc.dv.z(), 9.8, 1e-9);
  EXPECT_NEAR(inc.dp.z(), 4.9, 1e-9);
  std::ofstream(d / "bad.csv") << "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,9.8\n0.1,0,zero,0,0,0,9.8\n";
  EXPECT_THROW(read_imu_csv(d / "bad.csv"), std::runtime_error);
  std::ofstream(d / "back.csv") << "1,0,0,0,0,0,9.8\n0.5,0,0,0,0,0,9.8\n";
  EXPECT_THROW(read_imu_csv(d / "back.csv"), std::runtime_error);
}

}  // namespace
}  // namespace adit::slam
