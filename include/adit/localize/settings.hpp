#pragma once
// The Localizer's settings described once: name, unit, allowed range and meaning of every
// LocalizerConfig field an operator may change. The server's `[localizer]` section, its
// `--localizer-config FILE`, the bench's `--set` and docs/configuration.md all come from it.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "adit/localize/localizer_config.hpp"

namespace adit::localize {

/// Where a setting lives in a LocalizerConfig, by the field's type.
using SettingField = std::variant<int*, float*, double*, bool*, std::size_t*,
                                  registration::RobustKernel*, std::vector<double>*>;

struct Setting {
  std::string_view group;  ///< the heading it is listed under
  std::string_view name;   ///< the field's path in LocalizerConfig, e.g. "ransac.inlier_distance"
  std::string_view unit;   ///< "m", "deg", "" (a count, share or switch)
  double min = 0;          ///< allowed range of the value (of each element of a list)
  double max = 0;
  std::string_view meaning;  ///< one line
  SettingField (*field)(LocalizerConfig&) = nullptr;
};

/// A setting that does not exist or a value it cannot take; the message names both.
class SettingError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Every setting, in the order docs/configuration.md lists them.
std::span<const Setting> localizer_settings();

/// The setting called `name`, or nullptr.
const Setting* find_setting(std::string_view name);

/// Sets `name` from its value's text: one element per entry of `values` (a list takes any
/// number, comma-separated within an entry too; others exactly one). Numbers must parse
/// whole and lie in the setting's range; switches take true/false/1/0; kernels their name.
/// Throws SettingError naming the setting and what it accepts.
void set_setting(LocalizerConfig& config, std::string_view name,
                 const std::vector<std::string>& values);

/// "NAME=VALUE" (the bench's --set); the value as set_setting takes it.
void apply_assignment(LocalizerConfig& config, std::string_view assignment);

/// The setting's current value as its text form (lists comma-separated).
std::string setting_value(const LocalizerConfig& config, const Setting& setting);

/// Every setting as Markdown tables by group (name, default, unit, accepted values, meaning):
/// docs/configuration.md's body and `adit-server --help-localizer`.
std::string settings_markdown();

/// What the setting takes, e.g. "number in [0.01, 100]", for messages and docs.
std::string setting_accepts(const Setting& setting);

}  // namespace adit::localize
