#include "localizer_settings.hpp"

#include <fstream>

#include "adit/localize/settings.hpp"

namespace adit::server {
namespace {

constexpr const char* kSection = "localizer";

bool is_section_marker(const CLI::ConfigItem& item) {
  return item.name == "++" || item.name == "--";  // CLI11's section open and close
}

// The setting's name: the item's path below its first `skip` parents.
std::string setting_name(const CLI::ConfigItem& item, std::size_t skip) {
  std::string name;
  for (std::size_t i = skip; i < item.parents.size(); ++i) name += item.parents[i] + ".";
  return name + item.name;
}

}  // namespace

std::vector<CLI::ConfigItem> LocalizerSectionReader::from_config(std::istream& input) const {
  std::vector<CLI::ConfigItem> rest;
  for (auto& item : CLI::ConfigTOML::from_config(input)) {
    if (!item.parents.empty() && item.parents.front() == kSection) {
      if (!is_section_marker(item)) items_->push_back(std::move(item));
    } else {
      rest.push_back(std::move(item));
    }
  }
  return rest;
}

void apply_localizer_items(const std::vector<CLI::ConfigItem>& items, const std::string& source,
                           localize::LocalizerConfig& config) {
  for (const auto& item : items) {
    if (is_section_marker(item)) continue;
    const bool in_section = !item.parents.empty() && item.parents.front() == kSection;
    try {
      localize::set_setting(config, setting_name(item, in_section ? 1 : 0), item.inputs);
    } catch (const localize::SettingError& e) {
      throw localize::SettingError(source + ": " + e.what());
    }
  }
}

void read_localizer_file(const std::filesystem::path& file, localize::LocalizerConfig& config) {
  std::ifstream in(file);
  if (!in) {
    throw localize::SettingError("--localizer-config " + file.string() +
                                 ": cannot be read (missing, or no permission)");
  }
  const std::string source = "--localizer-config " + file.string();
  std::vector<CLI::ConfigItem> items;
  try {
    items = CLI::ConfigTOML().from_config(in);
  } catch (const CLI::Error& e) {
    throw localize::SettingError(source + ": " + e.what());
  }
  apply_localizer_items(items, source, config);
}

}  // namespace adit::server
