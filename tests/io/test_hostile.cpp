// Cross-format hostile input: every reader, fed small valid files cut at every byte
// offset, bit-flipped, or replaced by random bytes, either reads or throws ReadError.
// Never a crash, a hang or an unbounded allocation (this file also runs under ASan).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "adit/io/read.hpp"
#include "adit/io/write.hpp"

namespace fs = std::filesystem;
using namespace adit::io;

namespace {

adit::PointCloud small_cloud() {
  adit::PointCloud c;
  c.origin = {212345.0, 598765.0, -350.0};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-20.f, 20.f);
  for (int i = 0; i < 12; ++i) {
    c.points.emplace_back(u(rng), u(rng), u(rng));
    c.intensity.push_back(static_cast<float>(i * 10));
    c.time.push_back(100.0 + i * 0.01);
  }
  return c;
}

std::string bytes_of(const adit::PointCloud& c, Format f, const WriteOptions& o) {
  const fs::path p = fs::temp_directory_path() / ("adit_hostile_" + std::to_string(getpid()) + "." +
                                                  std::string(format_name(f)));
  write_cloud(p, c, f, o);
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(p);
  return ss.str();
}

struct Variant {
  const char* name;
  Format format;
  WriteOptions options;
  bool self_delimiting;  // no stated point count: a cut at a line end is a valid shorter file
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  auto add = [&v](const char* n, Format f, auto&& tweak, bool self_delimiting = false) {
    WriteOptions o;
    tweak(o);
    v.push_back({n, f, o, self_delimiting});
  };
  add("pcd ascii", Format::pcd, [](WriteOptions& o) { o.pcd = PcdEncoding::ascii; });
  add("pcd binary", Format::pcd, [](WriteOptions& o) { o.pcd = PcdEncoding::binary; });
  add("pcd binary_compressed", Format::pcd,
      [](WriteOptions& o) { o.pcd = PcdEncoding::binary_compressed; });
  add("ply ascii", Format::ply, [](WriteOptions& o) { o.ply = PlyEncoding::ascii; });
  add("ply binary le", Format::ply,
      [](WriteOptions& o) { o.ply = PlyEncoding::binary_little_endian; });
  add("ply binary be float", Format::ply, [](WriteOptions& o) {
    o.ply = PlyEncoding::binary_big_endian;
    o.ply_double = false;
  });
  add("las 1.2", Format::las, [](WriteOptions& o) { o.las_minor_version = 2; });
  add("las 1.4", Format::las, [](WriteOptions& o) { o.las_minor_version = 4; });
  add(
      "xyz", Format::xyz, [](WriteOptions&) {}, true);
  return v;
}

// Reads `data` as `name`; returns the point count, or -1 when refused with ReadError.
long try_read(const std::string& data, const std::string& name, std::optional<Format> f = {}) {
  try {
    return static_cast<long>(
        read_cloud(std::as_bytes(std::span(data.data(), data.size())), name, f).cloud.size());
  } catch (const ReadError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(name, 0), 0u) << "message does not start with the file name: " << what;
    return -1;
  }
}

}  // namespace

TEST(Hostile, EveryTruncationIsRefusedOrAValidPrefix) {
  const auto cloud = small_cloud();
  for (const auto& v : variants()) {
    SCOPED_TRACE(v.name);
    const std::string full = bytes_of(cloud, v.format, v.options);
    ASSERT_EQ(try_read(full, "full"), static_cast<long>(cloud.size()));
    int refused = 0;
    for (std::size_t cut = 0; cut < full.size(); ++cut) {
      const long n = try_read(full.substr(0, cut), "cut_" + std::to_string(cut));
      if (n < 0) {
        ++refused;
        continue;
      }
      // Only formats without a stated count may accept a cut file, and then with fewer points.
      EXPECT_TRUE(v.self_delimiting) << "accepted a file cut at byte " << cut << " of "
                                     << full.size() << " with " << n << " points";
      EXPECT_LE(n, static_cast<long>(cloud.size()));
    }
    EXPECT_GT(refused, 0);
  }
}

TEST(Hostile, BitFlipsNeverCrash) {
  const auto cloud = small_cloud();
  std::mt19937_64 rng(42);
  for (const auto& v : variants()) {
    SCOPED_TRACE(v.name);
    const std::string full = bytes_of(cloud, v.format, v.options);
    std::uniform_int_distribution<std::size_t> pos(0, full.size() - 1);
    for (int trial = 0; trial < 400; ++trial) {
      std::string s = full;
      for (int k = 0; k < 1 + trial % 4; ++k) s[pos(rng)] ^= static_cast<char>(1u << (rng() % 8));
      const long n = try_read(s, "flipped");
      EXPECT_LE(n, static_cast<long>(1u << 20));  // never invents a huge cloud from 1 KB
    }
  }
}

TEST(Hostile, RandomBytesAreRefusedUnderEveryFormatName) {
  std::mt19937_64 rng(1234);
  for (int trial = 0; trial < 200; ++trial) {
    std::string s(1 + rng() % 2048, '\0');
    for (auto& c : s) c = static_cast<char>(rng());
    EXPECT_EQ(try_read(s, "random"), -1);
    for (Format f : {Format::pcd, Format::ply, Format::las, Format::xyz})
      EXPECT_EQ(try_read(s, "random_as_" + std::string(format_name(f)), f), -1);
  }
}

TEST(Hostile, EmptyFileIsRefused) {
  EXPECT_EQ(try_read("", "empty.pcd"), -1);
  EXPECT_EQ(try_read("", "empty.las", Format::las), -1);
}

TEST(Hostile, WrongMagicUnderAForcedFormatIsRefused) {
  const auto cloud = small_cloud();
  const std::string ply = bytes_of(cloud, Format::ply, {});
  EXPECT_EQ(try_read(ply, "ply_as_las", Format::las), -1);
  EXPECT_EQ(try_read(ply, "ply_as_pcd", Format::pcd), -1);
  const std::string las = bytes_of(cloud, Format::las, {});
  EXPECT_EQ(try_read(las, "las_as_ply", Format::ply), -1);
  EXPECT_EQ(try_read(las, "las_as_xyz", Format::xyz), -1);
}
