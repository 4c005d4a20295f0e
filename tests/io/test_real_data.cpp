// Every .pcd and .ply file in the shared real data reads with the point count its
// header states (NaN points dropped and counted), with bounds matching Open3D's to
// 1 mm (tests/data/real_reference.json, made once by tests/data/make_real_reference.py),
// and the float32 UTM terrain tiles keep their stored float values exactly.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "adit/io/read.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kData = ADIT_SHARED_DATA;

nlohmann::json reference() {
  std::ifstream in(fs::path(ADIT_SOURCE_DIR) / "tests/data/real_reference.json");
  EXPECT_TRUE(in.good()) << "tests/data/real_reference.json missing";
  return nlohmann::json::parse(in);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// LZF decompression written from the format description (literal runs: ctrl < 32,
// ctrl + 1 bytes follow; back references: length ctrl >> 5 (+ next byte when 7) + 2,
// distance ((ctrl & 31) << 8) + next byte + 1), independent of liblzf.
std::string lzf_decompress_independently(const std::string& in, std::size_t out_size) {
  std::string out;
  out.reserve(out_size);
  std::size_t i = 0;
  while (i < in.size()) {
    const auto ctrl = static_cast<unsigned char>(in[i++]);
    if (ctrl < 32) {
      out.append(in, i, ctrl + 1u);
      i += ctrl + 1u;
    } else {
      std::size_t len = ctrl >> 5;
      if (len == 7) len += static_cast<unsigned char>(in.at(i++));
      const std::size_t back = ((ctrl & 31u) << 8) + static_cast<unsigned char>(in.at(i++)) + 1;
      if (back > out.size()) throw std::runtime_error("bad LZF back reference");
      std::size_t from = out.size() - back;
      for (std::size_t k = 0; k < len + 2; ++k) out.push_back(out[from++]);
    }
  }
  if (out.size() != out_size) throw std::runtime_error("LZF size mismatch");
  return out;
}

// x, y, z float32 values of a binary_compressed PCD whose fields are exactly x y z F 4.
std::vector<float> raw_xyz_floats(const std::string& file, std::size_t& points) {
  const std::size_t data = file.find("\nDATA binary_compressed\n");
  if (data == std::string::npos) throw std::runtime_error("not binary_compressed");
  if (file.find("\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n") == std::string::npos)
    throw std::runtime_error("not x y z F 4");
  const std::size_t p = file.find("\nPOINTS ");
  points = std::stoul(file.substr(p + 8));
  std::size_t body = data + 24;
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, file.data() + body, 4);
  std::memcpy(&uncompressed, file.data() + body + 4, 4);
  const std::string raw =
      lzf_decompress_independently(file.substr(body + 8, compressed), uncompressed);
  std::vector<float> v(raw.size() / 4);
  std::memcpy(v.data(), raw.data(), v.size() * 4);
  return v;  // field-major: all x, then all y, then all z
}

}  // namespace

TEST(RealData, EveryPcdAndPlyFileIsInTheReference) {
  ASSERT_TRUE(fs::is_directory(kData)) << kData;
  std::set<std::string> listed;
  const nlohmann::json ref = reference();
  for (const auto& f : ref["files"]) listed.insert(f["file"].get<std::string>());
  std::size_t found = 0;
  for (const auto& e : fs::recursive_directory_iterator(kData)) {
    const auto ext = e.path().extension();
    if (ext != ".pcd" && ext != ".ply") continue;
    ++found;
    EXPECT_TRUE(listed.count(fs::relative(e.path(), kData).string()))
        << e.path() << " has no reference: re-run tests/data/make_real_reference.py";
  }
  EXPECT_EQ(found, listed.size());
  EXPECT_GE(found, 15u);
}

TEST(RealData, CountsAndBoundsMatchOpen3d) {
  const nlohmann::json all = reference();
  ASSERT_GE(all["files"].size(), 15u);
  for (const auto& ref : all["files"]) {
    const std::string name = ref["file"].get<std::string>();
    SCOPED_TRACE(name);
    const auto r = adit::io::read_cloud(kData / name);
    const auto points = ref["points"].get<std::uint64_t>();
    const auto finite = ref["finite_points"].get<std::uint64_t>();
    EXPECT_EQ(r.declared_points, points);
    EXPECT_EQ(r.cloud.size(), finite);
    EXPECT_EQ(r.cloud.size() + r.dropped_nonfinite, r.declared_points);
    const adit::Bounds b = adit::bounds(r.cloud);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(b.min[a], ref["min"][a].get<double>(), 1e-3) << "axis " << a;
      EXPECT_NEAR(b.max[a], ref["max"][a].get<double>(), 1e-3) << "axis " << a;
    }
  }
}

TEST(RealData, NanHolesOfTheOrganizedKinectCloudAreDroppedAndCounted) {
  const auto r = adit::io::read_cloud(kData / "pcl_test/office1.pcd");
  EXPECT_EQ(r.declared_points, 640u * 480u);
  EXPECT_GT(r.dropped_nonfinite, 0u);
  EXPECT_EQ(r.cloud.size() + r.dropped_nonfinite, 640u * 480u);
}

TEST(RealData, Float32UtmTerrainKeepsItsStoredValuesExactly) {
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(kData / "pcl_terrain")) {
    if (e.path().extension() != ".pcd") continue;
    SCOPED_TRACE(e.path().string());
    ++files;
    std::size_t n = 0;
    const std::vector<float> raw = raw_xyz_floats(slurp(e.path()), n);
    ASSERT_EQ(raw.size(), 3 * n);
    const auto r = adit::io::read_cloud(e.path());
    ASSERT_EQ(r.cloud.size(), n);        // these tiles hold no NaN points
    EXPECT_GT(r.cloud.origin.y(), 5e6);  // UTM northings: float32 steps of 0.5 m
    std::size_t checked = 0;
    for (std::size_t i = 0; i < n; i += (i + 97 < n ? 97 : (i + 1 < n ? n - 1 - i : 1))) {
      const Eigen::Vector3d a = r.cloud.absolute(i);
      EXPECT_EQ(a.x(), static_cast<double>(raw[i])) << "point " << i;
      EXPECT_EQ(a.y(), static_cast<double>(raw[n + i])) << "point " << i;
      EXPECT_EQ(a.z(), static_cast<double>(raw[2 * n + i])) << "point " << i;
      ++checked;
    }
    EXPECT_GT(checked, n / 100);
  }
  EXPECT_EQ(files, 3u);
}
