#pragma once
// The Localizer's settings in adit-server's configuration: the `[localizer]` section of the
// --config file and a separate --localizer-config file, both TOML/INI as CLI11 reads them.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "adit/localize/localizer_config.hpp"

namespace adit::server {

/// CLI11's config reader that takes the `[localizer]` section's items out of what CLI11 sees
/// (its options are the server's) and keeps them for apply_localizer_items().
class LocalizerSectionReader : public CLI::ConfigTOML {
 public:
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override;
  const std::vector<CLI::ConfigItem>& localizer_items() const { return *items_; }

 private:
  std::shared_ptr<std::vector<CLI::ConfigItem>> items_ =
      std::make_shared<std::vector<CLI::ConfigItem>>();
};

/// Sets each item on `config`: its name below `[localizer]` (a dotted key or a subsection,
/// `[localizer.ransac]`) is the setting's. Throws localize::SettingError naming `source`,
/// the key and what it accepts.
void apply_localizer_items(const std::vector<CLI::ConfigItem>& items, const std::string& source,
                           localize::LocalizerConfig& config);

/// Reads a --localizer-config file: settings at its top level or under `[localizer]` (a
/// section such as `[ransac]` is the first part of its keys' names). Throws
/// localize::SettingError naming the file.
void read_localizer_file(const std::filesystem::path& file, localize::LocalizerConfig& config);

}  // namespace adit::server
