// Crash-safe writes: the target holds the previous file or the complete new one, never part
// of one; failures name the path and the system's reason; devices are written in place.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "adit/io/atomic_write.hpp"
#include "adit/io/write.hpp"

namespace fs = std::filesystem;
using namespace adit::io;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("adit_atomic_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string error_of(const fs::path& p, const std::function<void(std::ostream&)>& write) {
  try {
    write_atomically(p, write);
  } catch (const WriteError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AtomicWrite, WritesTheFileWithTheUsualPermissions) {
  const fs::path d = fresh_dir("new");
  const fs::path p = d / "out.txt";
  write_atomically(p, [](std::ostream& out) { out << "hello\n"; });
  EXPECT_EQ(slurp(p), "hello\n");
  const mode_t mask = ::umask(0);
  ::umask(mask);
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
  fs::remove_all(d);
}

TEST(AtomicWrite, AFailedWriteLeavesThePreviousFileAndNoTemporary) {
  const fs::path d = fresh_dir("keep");
  const fs::path p = d / "map.adm";
  write_atomically(p, [](std::ostream& out) { out << "previous"; });
  EXPECT_THROW(write_atomically(p,
                                [](std::ostream& out) {
                                  out << std::string(1 << 20, 'x');
                                  throw std::runtime_error("failed half way");
                                }),
               std::runtime_error);
  EXPECT_EQ(slurp(p), "previous");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
  fs::remove_all(d);
}

TEST(AtomicWrite, AFullDeviceIsAnErrorNamingIt) {
  ASSERT_TRUE(fs::is_character_file("/dev/full"));
  const std::string e =
      error_of("/dev/full", [](std::ostream& out) { out << std::string(1 << 20, 'x'); });
  EXPECT_NE(e.find("/dev/full"), std::string::npos) << e;
  EXPECT_NE(e.find("No space left on device"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));  // written in place, never replaced
  adit::PointCloud cloud;
  cloud.points.emplace_back(1.f, 2.f, 3.f);
  EXPECT_THROW(write_cloud("/dev/full", cloud, Format::xyz), WriteError);
}

TEST(AtomicWrite, AnUnusableTargetIsAnErrorNamingIt) {
  const fs::path d = fresh_dir("bad");
  const fs::path file = d / "regular";
  write_atomically(file, [](std::ostream& out) { out << "x"; });
  const std::string under = error_of(file / "out.adm", [](std::ostream& out) { out << "y"; });
  EXPECT_NE(under.find((file / "out.adm").string()), std::string::npos) << under;
  EXPECT_NE(under.find("Not a directory"), std::string::npos) << under;
  const std::string dir = error_of(d, [](std::ostream& out) { out << "y"; });
  EXPECT_NE(dir.find("is a directory"), std::string::npos) << dir;
  const std::string missing =
      error_of(d / "no" / "such" / "dir" / "f", [](std::ostream& out) { out << "y"; });
  EXPECT_NE(missing.find("No such file or directory"), std::string::npos) << missing;
  fs::remove_all(d);
}
