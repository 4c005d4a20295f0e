#include "adit/localize/settings.hpp"

namespace adit::localize {

std::string settings_markdown() {
  const LocalizerConfig defaults;
  std::string out;
  std::string_view group;
  for (const Setting& s : localizer_settings()) {
    if (s.group != group) {
      group = s.group;
      out += (out.empty() ? "" : "\n") + std::string("### ") + std::string(group) + "\n\n";
      out += "| name | default | unit | accepts | meaning |\n|---|---|---|---|---|\n";
    }
    const std::string value = setting_value(defaults, s);
    out += "| `" + std::string(s.name) + "` | " + (value.empty() ? "(empty)" : "`" + value + "`") +
           " | " + std::string(s.unit) + " | " + setting_accepts(s) + " | " +
           std::string(s.meaning) + " |\n";
  }
  return out;
}

}  // namespace adit::localize
