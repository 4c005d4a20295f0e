#pragma once
// A map package built from a synthetic cloud into a temporary folder that is removed with
// the object (also when a test's assertion returns early).

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "adit/cloud.hpp"
#include "adit/map/build.hpp"
#include "adit/map/package.hpp"
#include "adit/trajectory.hpp"

namespace adit::test {

class SyntheticPackage {
 public:
  /// Packs `cloud` (grid origin and float offsets) as `name`.adm, CRS EPSG:5186.
  SyntheticPackage(const PointCloud& cloud, const std::string& name)
      : dir_(std::filesystem::temp_directory_path() /
             ("adit-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
    const auto file = dir_ / (name + ".adm");
    map::write_package(file, map::build_map(cloud, Trajectory{}, "EPSG:5186"));
    package_ = std::make_shared<const map::MapPackage>(file);
  }
  ~SyntheticPackage() {
    package_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  SyntheticPackage(const SyntheticPackage&) = delete;
  SyntheticPackage& operator=(const SyntheticPackage&) = delete;

  const std::shared_ptr<const map::MapPackage>& package() const { return package_; }

 private:
  std::filesystem::path dir_;
  std::shared_ptr<const map::MapPackage> package_;
};

}  // namespace adit::test
