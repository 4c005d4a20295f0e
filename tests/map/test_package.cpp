// The .adm map package: round trip bit for bit, and refusal of damaged files.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "adit/map/crc32c.hpp"
#include "adit/map/package.hpp"

namespace {

using namespace adit::map;
namespace fs = std::filesystem;

fs::path temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "adit_test_map";
  fs::create_directories(dir);
  return dir / name;
}

MapContents make_contents(int n, unsigned seed) {
  MapContents c;
  c.crs = "EPSG:5186";
  c.origin = {234567.0, 543210.0, -310.0};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-50.f, 50.f);
  std::normal_distribution<float> g(0.f, 1.f);
  for (int i = 0; i < n; ++i) {
    c.points.emplace_back(u(rng), u(rng), u(rng) * 0.1f);
    c.normals.push_back(Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized());
  }
  c.features = adit::registration::Features::NullaryExpr(adit::registration::kFpfhBins, n,
                                                         [&]() { return std::abs(g(rng)) * 10.f; });
  for (int i = 0; i < 7; ++i) c.viewpoints.emplace_back(i * 3.f, 0.5f, 1.5f);
  c.occupancy.resize(257);
  for (auto& b : c.occupancy) b = static_cast<std::byte>(rng() & 0xFF);
  Zone z;
  z.name = "level 310";
  z.outline = {{234500.0, 543200.0}, {234600.0, 543200.0}, {234600.0, 543260.0}};
  z.zmin = -320.0;
  z.zmax = -300.0;
  c.zones.push_back(z);
  c.build_json = R"({"voxel_size": 0.5})";
  c.provenance_json = R"({"inputs": ["mine.las"]})";
  return c;
}

LoadOptions raw() {
  LoadOptions o;
  o.load_occupancy = false;  // the random blob is not an OctoMap
  return o;
}

std::vector<char> read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const fs::path& p, const std::vector<char>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string load_error(const fs::path& p) {
  try {
    MapPackage m(p, raw());
  } catch (const PackageError& e) {
    return e.what();
  }
  return "";
}

TEST(Crc32c, KnownValues) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32c(std::as_bytes(std::span<const char>(s.data(), s.size()))), 0xE3069283u);
  EXPECT_EQ(crc32c({}), 0u);
  // Incremental equals one-shot, across the 8-byte stride.
  std::vector<std::byte> data(1000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::byte>(i * 7 + 3);
  const std::span<const std::byte> all(data);
  EXPECT_EQ(crc32c(all.subspan(13), crc32c(all.first(13))), crc32c(all));
}

TEST(MapPackage, RoundTripBitForBit) {
  const MapContents c = make_contents(1000, 1);
  const fs::path p = temp_path("roundtrip.adm");
  write_package(p, c);
  const MapPackage m(p, raw());
  ASSERT_EQ(m.size(), 1000u);
  EXPECT_EQ(m.format_version(), kFormatVersion);
  EXPECT_EQ(m.crs().code(), "EPSG:5186");
  EXPECT_EQ(m.origin(), c.origin);
  EXPECT_EQ(std::memcmp(m.points().data(), c.points.data(), 1000 * 12), 0);
  EXPECT_EQ(std::memcmp(m.normals().data(), c.normals.data(), 1000 * 12), 0);
  EXPECT_EQ(std::memcmp(m.features().data(), c.features.data(), 1000 * 33 * 4), 0);
  EXPECT_TRUE(m.features() == c.features);
  ASSERT_EQ(m.viewpoints().size(), 7u);
  EXPECT_EQ(m.viewpoints()[6], c.viewpoints[6]);
  ASSERT_EQ(m.occupancy_blob().size(), 257u);
  EXPECT_EQ(std::memcmp(m.occupancy_blob().data(), c.occupancy.data(), 257), 0);
  ASSERT_NE(m.zone("level 310"), nullptr);
  EXPECT_EQ(m.zone("level 310")->zmin, -320.0);
  EXPECT_EQ(m.zone("nope"), nullptr);
  // Spans point into the mapping: nothing was copied.
  const auto b = m.sections();
  ASSERT_EQ(b.size(), 6u);
  EXPECT_EQ(b[5].name, "fpfh_index");
  EXPECT_GT(b[5].size, 0u);
  EXPECT_EQ(b[0].name, "points");
  EXPECT_EQ(b[0].offset % 64, 0u);
  // The point index was built once, at load.
  const auto nn = m.point_index().nearest(c.points[123]);
  EXPECT_EQ(nn.index, 123);
  ASSERT_EQ(m.feature_valid().size(), 1000u);
  EXPECT_EQ(m.feature_index().size(), 1000u);
  const adit::registration::Features q = c.features.col(321);
  const auto fnn = m.feature_index().knn(q, 1, -1);
  EXPECT_EQ(fnn.indices(0, 0), 321);
  EXPECT_EQ(m.feature_index_source(), IndexSource::restored);
  // The version id is the whole file's checksum. FLANN shuffles its randomized trees with
  // std::random_device, so only the stored index differs between two packs of one map:
  // without it, the same contents give the same bytes.
  MapContents d = c;
  d.feature_index.reset();
  const fs::path p2 = temp_path("roundtrip2.adm"), p3 = temp_path("roundtrip3.adm");
  write_package(p2, d);
  write_package(p3, d);
  EXPECT_EQ(MapPackage(p2, raw()).version_id(), MapPackage(p3, raw()).version_id());
  EXPECT_EQ(read_all(p2), read_all(p3));
  EXPECT_EQ(m.version_hex().size(), 8u);
  for (const auto& check : verify_package(p)) EXPECT_TRUE(check.ok()) << check.what;
}

// The stored FPFH index is restored tree for tree and answers as one built from the same
// descriptors; a loader asking for another config, or a package without an index, builds it.
TEST(MapPackage, StoredFeatureIndexIsRestored) {
  MapContents c = make_contents(2000, 11);
  for (int i = 0; i < 2000; i += 7) c.features.col(i).setZero();  // invalid descriptors
  const fs::path p = temp_path("index.adm");
  write_package(p, c);
  const MapPackage restored(p, raw());
  ASSERT_EQ(restored.feature_index_source(), IndexSource::restored);
  const adit::registration::FeatureIndex built(c.features, restored.feature_valid(), {});
  EXPECT_EQ(restored.feature_index().size(), built.size());
  std::mt19937 rng(12);
  std::normal_distribution<float> g(0.f, 1.f);
  const adit::registration::Features queries = adit::registration::Features::NullaryExpr(
      adit::registration::kFpfhBins, 200, [&]() { return std::abs(g(rng)) * 10.f; });
  // FLANN's randomized trees differ build to build: the restored trees are the stored ones.
  const auto& stored = restored.sections()[5];
  const auto file = read_all(p);
  const std::vector<std::uint8_t> stored_bytes(file.begin() + stored.offset,
                                               file.begin() + stored.offset + stored.size);
  EXPECT_EQ(restored.feature_index().serialize(), stored_bytes);
  const auto a = restored.feature_index().knn(queries, 3, -1);
  const auto b = built.knn(queries, 3, -1);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.squared_distances, b.squared_distances);
  EXPECT_NE(restored.header_json().find("\"feature_index\""), std::string::npos);

  LoadOptions other = raw();
  other.feature_index.trees = 2;
  const MapPackage rebuilt(p, other);
  EXPECT_EQ(rebuilt.feature_index_source(), IndexSource::built);
  EXPECT_EQ(rebuilt.feature_index().config().trees, 2);

  LoadOptions none = raw();
  none.build_feature_index = false;
  EXPECT_EQ(MapPackage(p, none).feature_index_source(), IndexSource::none);

  c.feature_index.reset();
  write_package(p, c);
  const MapPackage unstored(p, raw());
  EXPECT_EQ(unstored.sections()[5].size, 0u);
  EXPECT_EQ(unstored.header_json().find("\"feature_index\""), std::string::npos);
  EXPECT_EQ(unstored.feature_index_source(), IndexSource::built);
  EXPECT_EQ(unstored.feature_index().knn(queries, 3, -1).indices,
            built.knn(queries, 3, -1).indices);
}

TEST(MapPackage, EmptyOptionalSections) {
  MapContents c = make_contents(10, 2);
  c.viewpoints.clear();
  c.occupancy.clear();
  c.zones.clear();
  const fs::path p = temp_path("minimal.adm");
  write_package(p, c);
  const MapPackage m(p);
  EXPECT_EQ(m.size(), 10u);
  EXPECT_TRUE(m.viewpoints().empty());
  EXPECT_FALSE(m.has_occupancy());
  EXPECT_EQ(m.occupancy_at({0, 0, 0}), Occupancy::unknown);
}

TEST(MapPackage, RefusesInconsistentContents) {
  MapContents c = make_contents(10, 3);
  c.normals.pop_back();
  EXPECT_THROW(write_package(temp_path("bad.adm"), c), PackageError);
  c = make_contents(10, 3);
  c.crs = "EPSG:9999";
  EXPECT_THROW(write_package(temp_path("bad.adm"), c), PackageError);
  c = make_contents(10, 3);
  c.points[3].x() = NAN;
  EXPECT_THROW(write_package(temp_path("bad.adm"), c), PackageError);
  c = make_contents(10, 3);
  c.build_json = "[1,";
  EXPECT_THROW(write_package(temp_path("bad.adm"), c), PackageError);
  EXPECT_FALSE(fs::exists(temp_path("bad.adm")));
}

TEST(MapPackage, RefusesStoredValuesTheEngineCannotUse) {
  // Checksums match (the writer stored them); the loader still refuses, naming the point.
  const auto refused = [](MapContents c, const std::string& name) -> std::string {
    write_package(temp_path(name), c);
    try {
      MapPackage m(temp_path(name), raw());
    } catch (const PackageError& e) {
      return e.what();
    }
    return "";
  };
  MapContents far = make_contents(10, 3);
  far.points[3] = Eigen::Vector3f(1e38f, 0.f, 0.f);
  EXPECT_NE(refused(far, "far.adm").find("point 3 "), std::string::npos);
  MapContents nan = make_contents(10, 3);  // its FPFH index refuses it already
  nan.features(4, 5) = NAN;
  EXPECT_THROW(write_package(temp_path("nan_fpfh.adm"), nan), PackageError);
  MapContents negative = make_contents(10, 3);
  negative.features(0, 7) = -1.f;
  EXPECT_NE(refused(negative, "negative_fpfh.adm").find("FPFH of point 7 "), std::string::npos);
}

TEST(MapPackage, RefusesTruncatedFiles) {
  const fs::path p = temp_path("full.adm");
  write_package(p, make_contents(300, 4));
  const auto bytes = read_all(p);
  const fs::path t = temp_path("truncated.adm");
  std::mt19937 rng(4);
  std::vector<std::size_t> cuts{
      0, 1, 7, 8, 63, 64, 65, 127, 128, bytes.size() - 16, bytes.size() - 1};
  for (int i = 0; i < 60; ++i) cuts.push_back(rng() % bytes.size());
  for (const std::size_t cut : cuts) {
    write_all(t, std::vector<char>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
    const std::string e = load_error(t);
    EXPECT_NE(e.find("truncated"), std::string::npos) << "cut at " << cut << ": " << e;
    EXPECT_NE(e.find("truncated.adm"), std::string::npos) << e;  // names the file
  }
  // Extra bytes after the end are refused too.
  auto longer = bytes;
  longer.push_back('x');
  write_all(t, longer);
  EXPECT_NE(load_error(t).find("after its end"), std::string::npos);
}

TEST(MapPackage, RefusesABitFlipInEverySection) {
  const fs::path p = temp_path("flip_src.adm");
  write_package(p, make_contents(200, 5));
  const auto bytes = read_all(p);
  const MapPackage m(p, raw());
  struct Region {
    std::string name;
    std::size_t begin, end;
  };
  std::vector<Region> regions{
      {"header", 0, 64}, {"table", 64, 64 + 6 * 64}, {"footer", bytes.size() - 16, bytes.size()}};
  for (const auto& s : m.sections())
    if (s.size) regions.push_back({s.name, s.offset, s.offset + s.size});
  const fs::path f = temp_path("flipped.adm");
  std::mt19937 rng(5);
  for (const auto& r : regions) {
    for (int k = 0; k < 12; ++k) {
      const std::size_t at = r.begin + rng() % (r.end - r.begin);
      auto bad = bytes;
      bad[at] = static_cast<char>(bad[at] ^ (1 << (rng() % 8)));
      write_all(f, bad);
      const std::string e = load_error(f);
      EXPECT_FALSE(e.empty()) << r.name << " byte " << at;
    }
  }
  // A flip inside a data section is reported as that section's checksum.
  const auto& pts = m.sections()[0];
  auto bad = bytes;
  bad[pts.offset + 5] ^= 0x10;
  write_all(f, bad);
  EXPECT_NE(load_error(f).find("section points checksum mismatch"), std::string::npos);
  // Every byte of the file, flipped in turn, is refused (JSON and padding included).
  for (std::size_t at = 0; at < bytes.size(); at += 97) {
    auto b = bytes;
    b[at] ^= 0x01;
    write_all(f, b);
    EXPECT_FALSE(load_error(f).empty()) << "byte " << at;
  }
  // verify_package lists what failed without stopping.
  bad = bytes;
  bad[pts.offset + 5] ^= 0x10;
  write_all(f, bad);
  int failed = 0;
  for (const auto& c : verify_package(f)) failed += !c.ok();
  EXPECT_EQ(failed, 2);  // the points section and the whole file
}

TEST(MapPackage, RefusesWrongMagicAndVersion) {
  const fs::path p = temp_path("v.adm");
  write_package(p, make_contents(50, 6));
  auto bytes = read_all(p);
  auto bad = bytes;
  bad[0] = 'X';
  write_all(p, bad);
  EXPECT_NE(load_error(p).find("not an Adit map package"), std::string::npos);
  bad = bytes;
  bad[8] = 2;  // format version 2
  write_all(p, bad);
  const std::string e = load_error(p);
  EXPECT_NE(e.find("format version 2"), std::string::npos) << e;
  write_all(p, std::vector<char>{'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0});
  EXPECT_NE(load_error(p).find("not an Adit map package"), std::string::npos);
  EXPECT_THROW(MapPackage(temp_path("does_not_exist.adm")), std::runtime_error);
}

}  // namespace
