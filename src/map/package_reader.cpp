#include <octomap/OcTree.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <istream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <streambuf>

#include "adit/io/coordinate_limits.hpp"
#include "adit/io/mapped_file.hpp"
#include "package_format.hpp"
#include "zones_json.hpp"

namespace adit::map {

namespace {

// An istream over bytes already in memory (the mapping), without copying them.
class SpanBuffer : public std::streambuf {
 public:
  explicit SpanBuffer(std::span<const std::byte> bytes) {
    char* p = const_cast<char*>(reinterpret_cast<const char*>(bytes.data()));
    setg(p, p, p + bytes.size());
  }
};

}  // namespace

struct MapPackage::Impl {
  std::filesystem::path path;
  io::MappedFile file;
  detail::Layout layout;
  std::string json_text;
  std::optional<geo::Crs> crs;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Zone> zones;
  std::vector<SectionInfo> sections;
  std::span<const Eigen::Vector3f> points, normals, viewpoints;
  const float* fpfh = nullptr;
  std::span<const std::byte> occupancy;
  std::unique_ptr<octomap::OcTree> octree;
  std::optional<registration::PointIndex> index;
  std::optional<registration::FeatureIndex> feature_index;
  IndexSource feature_index_source = IndexSource::none;
  std::optional<registration::FeatureIndexConfig> stored_index_config;
  std::vector<std::uint8_t> feature_valid;

  explicit Impl(const std::filesystem::path& p) : path(p), file(p) {}

  // Checksums catch damage, not a writer that stored garbage: every point must lie within a
  // reader's reach of the origin, every normal be finite, every FPFH bin finite and >= 0.
  void check_values() const {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!(points[i].cwiseAbs().maxCoeff() <= static_cast<float>(io::kMaxReach)))
        fail("point " + std::to_string(i) + " is not finite or lies beyond " +
             std::to_string(static_cast<int>(io::kMaxReach)) +
             " m of the origin: the package was written wrong");
      if (!normals[i].allFinite())
        fail("normal " + std::to_string(i) + " is not finite: the package was written wrong");
    }
    const std::size_t bins = points.size() * registration::kFpfhBins;
    for (std::size_t k = 0; k < bins; ++k)
      if (!(fpfh[k] >= 0.f && fpfh[k] <= std::numeric_limits<float>::max()))
        fail("FPFH of point " + std::to_string(k / registration::kFpfhBins) +
             " is negative or not finite: the package was written wrong");
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw PackageError(path.string() + ": " + what);
  }

  const detail::SectionEntry* find(std::string_view name) const {
    for (const auto& s : layout.sections)
      if (detail::section_name(s) == name) return &s;
    return nullptr;
  }

  const detail::SectionEntry& require(std::string_view name, detail::DType type,
                                      std::uint32_t components) const {
    const auto* s = find(name);
    if (!s) fail("has no '" + std::string(name) + "' section");
    if (s->dtype != static_cast<std::uint32_t>(type) || s->components != components)
      fail("section '" + std::string(name) + "' has the wrong element type or components");
    return *s;
  }

  template <typename T>
  std::span<const T> view(const detail::SectionEntry& s) const {
    const std::byte* base = file.bytes().data() + s.offset;
    return {reinterpret_cast<const T*>(base), static_cast<std::size_t>(s.count)};
  }

  void parse_json() {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(json_text);
      if (!j.is_object()) fail("JSON header is not an object");
      if (j.value("format", "") != "adit-map")
        fail("JSON header does not name the adit-map format");
      const auto& o = j.at("origin");
      if (!o.is_array() || o.size() != 3) fail("JSON header: origin must be [E, N, H]");
      for (int a = 0; a < 3; ++a) origin[a] = o.at(a).get<double>();
      if (!origin.allFinite()) fail("JSON header: origin is not finite");
      crs = geo::Crs::parse(j.at("crs").at("code").get<std::string>());
      zones = detail::zones_from_json(j.value("zones", nlohmann::json::array()));
      if (const auto fi = j.find("feature_index"); fi != j.end()) {
        stored_index_config = detail::index_config_from_json(*fi);
        if (!stored_index_config) fail("JSON header: feature_index is not an index config");
      }
      if (j.at("counts").at("points").get<std::uint64_t>() != points.size())
        fail("JSON header's point count disagrees with the points section");
    } catch (const nlohmann::json::exception& e) {
      fail(std::string("JSON header is malformed: ") + e.what());
    } catch (const geo::CrsError& e) {
      fail(std::string("JSON header: ") + e.what());
    } catch (const ZoneError& e) {
      fail(std::string("JSON header: zones: ") + e.what());
    }
  }

  // OcTree::readBinary would print its header to stderr; the header (written by
  // writeBinary) is read here and the node data handed to readBinaryData.
  void load_octree() {
    if (occupancy.empty()) return;
    SpanBuffer buf(occupancy);
    std::istream in(&buf);
    std::string line, id;
    std::getline(in, line);
    if (line.rfind("# Octomap OcTree binary file", 0) != 0)
      fail("occupancy section is not an OctoMap binary stream");
    std::size_t nodes = 0;
    double resolution = 0.0;
    bool data = false;
    while (!data && std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream fields(line);
      std::string key;
      fields >> key;
      if (key == "id")
        fields >> id;
      else if (key == "size")
        fields >> nodes;
      else if (key == "res")
        fields >> resolution;
      else if (key == "data")
        data = true;
      else
        fail("occupancy section: unknown OctoMap header line '" + line + "'");
      if (fields.fail()) fail("occupancy section: malformed OctoMap header line '" + line + "'");
    }
    if (!data || id != "OcTree" || !(resolution > 0.0) || !std::isfinite(resolution))
      fail("occupancy section: OctoMap header lacks an OcTree id, resolution or data line");
    auto tree = std::make_unique<octomap::OcTree>(resolution);
    if (nodes > 0) tree->readBinaryData(in);
    if (!in || tree->size() != nodes)
      fail("occupancy section: OctoMap data holds " + std::to_string(tree->size()) +
           " nodes, its header says " + std::to_string(nodes));
    octree = std::move(tree);
  }

  void load_feature_index(const LoadOptions& options, const registration::Features& features) {
    const auto* stored = find("fpfh_index");
    const bool same_config = stored_index_config &&
                             stored_index_config->search == options.feature_index.search &&
                             stored_index_config->trees == options.feature_index.trees &&
                             stored_index_config->leaf_size == options.feature_index.leaf_size;
    if (stored && stored->size > 0 && same_config) {
      const auto bytes = file.bytes().subspan(stored->offset, stored->size);
      const auto* b = reinterpret_cast<const std::uint8_t*>(bytes.data());
      try {
        feature_index =
            registration::FeatureIndex::restore(features, feature_valid, options.feature_index,
                                                std::vector<std::uint8_t>(b, b + bytes.size()));
      } catch (const std::invalid_argument& e) {
        fail(std::string("section fpfh_index does not fit the package's descriptors: ") + e.what());
      }
      feature_index_source = IndexSource::restored;
      return;
    }
    feature_index.emplace(features, feature_valid, options.feature_index);
    feature_index_source = IndexSource::built;
  }
};

MapPackage::MapPackage(const std::filesystem::path& path, const LoadOptions& options)
    : impl_(std::make_unique<Impl>(path)) {
  Impl& m = *impl_;
  m.layout = detail::parse_layout(m.file.bytes(), path.string(), nullptr);
  m.json_text.assign(reinterpret_cast<const char*>(m.layout.json.data()), m.layout.json.size());
  using detail::DType;
  const auto& pts = m.require("points", DType::f32, 3);
  const auto& nrm = m.require("normals", DType::f32, 3);
  const auto& fp = m.require("fpfh", DType::f32, registration::kFpfhBins);
  if (nrm.count != pts.count || fp.count != pts.count)
    m.fail("sections disagree on the number of points (points " + std::to_string(pts.count) +
           ", normals " + std::to_string(nrm.count) + ", fpfh " + std::to_string(fp.count) + ")");
  m.points = m.view<Eigen::Vector3f>(pts);
  m.normals = m.view<Eigen::Vector3f>(nrm);
  m.fpfh = reinterpret_cast<const float*>(m.file.bytes().data() + fp.offset);
  if (const auto* v = m.find("viewpoints")) {
    if (v->dtype != static_cast<std::uint32_t>(DType::f32) || v->components != 3)
      m.fail("section 'viewpoints' has the wrong element type");
    m.viewpoints = m.view<Eigen::Vector3f>(*v);
  }
  if (const auto* o = m.find("occupancy")) m.occupancy = m.file.bytes().subspan(o->offset, o->size);
  m.check_values();
  for (const auto& s : m.layout.sections)
    m.sections.push_back({detail::section_name(s), std::string(detail::dtype_name(s.dtype)),
                          s.components, s.count, s.offset, s.size, s.crc});
  m.parse_json();
  if (options.load_occupancy) m.load_octree();
  if (options.build_point_index && !m.points.empty())
    m.index.emplace(registration::Points(m.points.begin(), m.points.end()));
  const auto features = this->features();
  m.feature_valid = detail::valid_features(features);
  if (options.build_feature_index &&
      std::find(m.feature_valid.begin(), m.feature_valid.end(), 1) != m.feature_valid.end())
    m.load_feature_index(options, registration::Features(features));
}

MapPackage::~MapPackage() = default;
MapPackage::MapPackage(MapPackage&&) noexcept = default;
MapPackage& MapPackage::operator=(MapPackage&&) noexcept = default;

const std::filesystem::path& MapPackage::path() const {
  return impl_->path;
}
std::uint32_t MapPackage::format_version() const {
  return impl_->layout.header.version;
}
std::uint32_t MapPackage::version_id() const {
  return impl_->layout.footer.file_crc;
}
std::string MapPackage::version_hex() const {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", version_id());
  return buf;
}
std::uint64_t MapPackage::file_size() const {
  return impl_->file.size();
}
const geo::Crs& MapPackage::crs() const {
  return *impl_->crs;
}
const Eigen::Vector3d& MapPackage::origin() const {
  return impl_->origin;
}
std::size_t MapPackage::size() const {
  return impl_->points.size();
}
std::span<const Eigen::Vector3f> MapPackage::points() const {
  return impl_->points;
}
std::span<const Eigen::Vector3f> MapPackage::normals() const {
  return impl_->normals;
}
Eigen::Map<const registration::Features> MapPackage::features() const {
  return {impl_->fpfh, registration::kFpfhBins, static_cast<Eigen::Index>(size())};
}
std::span<const Eigen::Vector3f> MapPackage::viewpoints() const {
  return impl_->viewpoints;
}
std::span<const std::byte> MapPackage::occupancy_blob() const {
  return impl_->occupancy;
}
bool MapPackage::has_occupancy() const {
  return impl_->octree != nullptr;
}
double MapPackage::occupancy_resolution() const {
  return impl_->octree ? impl_->octree->getResolution() : 0.0;
}

Occupancy MapPackage::occupancy_at(const Eigen::Vector3f& p) const {
  if (!impl_->octree || !p.allFinite()) return Occupancy::unknown;
  const octomap::OcTreeNode* node = impl_->octree->search(p.x(), p.y(), p.z());
  if (!node) return Occupancy::unknown;
  return impl_->octree->isNodeOccupied(node) ? Occupancy::occupied : Occupancy::free;
}

const std::vector<Zone>& MapPackage::zones() const {
  return impl_->zones;
}
const Zone* MapPackage::zone(std::string_view name) const {
  for (const auto& z : impl_->zones)
    if (z.name == name) return &z;
  return nullptr;
}

const registration::PointIndex& MapPackage::point_index() const {
  if (!impl_->index) throw std::logic_error("map package loaded without its point index");
  return *impl_->index;
}

const registration::FeatureIndex& MapPackage::feature_index() const {
  if (!impl_->feature_index) throw std::logic_error("map package loaded without its feature index");
  return *impl_->feature_index;
}

IndexSource MapPackage::feature_index_source() const {
  return impl_->feature_index_source;
}

const std::vector<std::uint8_t>& MapPackage::feature_valid() const {
  return impl_->feature_valid;
}

const std::string& MapPackage::header_json() const {
  return impl_->json_text;
}
const std::vector<SectionInfo>& MapPackage::sections() const {
  return impl_->sections;
}

std::vector<ChecksumCheck> verify_package(const std::filesystem::path& path) {
  const io::MappedFile file(path);
  std::vector<ChecksumCheck> checks;
  detail::parse_layout(file.bytes(), path.string(), &checks);
  return checks;
}

}  // namespace adit::map
