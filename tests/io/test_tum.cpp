#include <gtest/gtest.h>

#include <sstream>

#include "adit/io/read.hpp"
#include "adit/io/tum.hpp"

using adit::io::parse_tum;
using adit::io::ReadError;

TEST(Tum, RoundTripKeepsMicrometres) {
  adit::Trajectory traj;
  for (int i = 0; i < 5; ++i) {
    adit::TimedPose3 p;
    p.t = 1700000000.123456789 + i * 0.1;
    p.T.linear() = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(0.2, 0.3, 1).normalized()).matrix();
    p.T.translation() = Eigen::Vector3d(212345.678901 + i, 598765.432101, -350.25);
    traj.poses.push_back(p);
  }
  std::ostringstream out;
  adit::io::write_tum(out, traj);
  const auto back = parse_tum(out.str(), "mem.tum");
  ASSERT_EQ(back.size(), traj.size());
  for (std::size_t i = 0; i < traj.size(); ++i) {
    EXPECT_NEAR(back.poses[i].t, traj.poses[i].t, 1e-6);
    EXPECT_LT((back.poses[i].T.translation() - traj.poses[i].T.translation()).norm(), 2e-6);
    EXPECT_TRUE(back.poses[i].T.linear().isApprox(traj.poses[i].T.linear(), 1e-8));
  }
}

TEST(Tum, SkipsCommentsAndCrlf) {
  const auto t =
      parse_tum("# t x y z qx qy qz qw\r\n0 1 2 3 0 0 0 1\r\n\r\n1 1 2 3 0 0 0 1\r\n", "a");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.poses[1].t, 1.0);
}

TEST(Tum, RefusesMalformedLinesNamingThem) {
  struct Case {
    const char* text;
    const char* expect;
  } cases[] = {
      {"0 1 2 3 0 0 0\n", "line 1"},
      {"0 1 2 3 0 0 0 1\n0 1 2 x 0 0 0 1\n", "line 2"},
      {"0 1 2 3 0 0 0 2\n", "quaternion norm"},
      {"0 1 2 3 0 0 0 0\n", "quaternion norm"},
      {"5 1 2 3 0 0 0 1\n4 1 2 3 0 0 0 1\n", "backwards"},
      {"0 nan 2 3 0 0 0 1\n", "line 1"},
  };
  for (const auto& c : cases) {
    try {
      parse_tum(c.text, "bad.tum");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const ReadError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.tum"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}
