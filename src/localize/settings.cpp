#include "adit/localize/settings.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace adit::localize {
namespace {

using registration::RobustKernel;

constexpr std::array<std::pair<std::string_view, RobustKernel>, 5> kKernels = {{
    {"none", RobustKernel::none},
    {"huber", RobustKernel::huber},
    {"cauchy", RobustKernel::cauchy},
    {"tukey", RobustKernel::tukey},
    {"geman_mcclure", RobustKernel::geman_mcclure},
}};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

[[noreturn]] void refuse(const Setting& s, std::string_view value) {
  throw SettingError("localizer setting '" + std::string(s.name) + "': '" + std::string(value) +
                     "' is not a valid value; expected " + setting_accepts(s));
}

double parse_number(const Setting& s, std::string_view text, bool integral) {
  const std::string_view t = trim(text);
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
    refuse(s, text);
  if (integral && v != std::floor(v)) refuse(s, text);
  if (v < s.min || v > s.max) refuse(s, text);
  return v;
}

bool parse_switch(const Setting& s, std::string_view text) {
  const std::string_view t = trim(text);
  if (t == "true" || t == "1" || t == "on" || t == "yes") return true;
  if (t == "false" || t == "0" || t == "off" || t == "no") return false;
  refuse(s, text);
}

RobustKernel parse_kernel(const Setting& s, std::string_view text) {
  for (const auto& [name, k] : kKernels)
    if (trim(text) == name) return k;
  refuse(s, text);
}

// Entries split at commas, empty pieces dropped ("" and "[]"-style empty lists: no element).
std::vector<std::string_view> elements(const std::vector<std::string>& values) {
  std::vector<std::string_view> out;
  for (const std::string& v : values) {
    std::string_view rest = v;
    while (true) {
      const auto comma = rest.find(',');
      const std::string_view piece = trim(rest.substr(0, comma));
      if (!piece.empty()) out.push_back(piece);
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  return out;
}

// The shortest text that reads back as the same value (float fields compare as floats).
std::string number_text(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  for (int p = 1; p < std::numeric_limits<double>::max_digits10; ++p) {
    std::ostringstream o;
    o.precision(p);
    o << v;
    const double back = std::stod(o.str());
    if (back == v || static_cast<double>(static_cast<float>(back)) == v) return o.str();
  }
  std::ostringstream o;
  o.precision(std::numeric_limits<double>::max_digits10);
  o << v;
  return o.str();
}

}  // namespace

std::string setting_accepts(const Setting& s) {
  LocalizerConfig scratch;
  const SettingField f = s.field(scratch);
  const std::string range = "[" + number_text(s.min) + ", " + number_text(s.max) + "]";
  if (std::holds_alternative<bool*>(f)) return "true or false";
  if (std::holds_alternative<RobustKernel*>(f))
    return "one of none, huber, cauchy, tukey, geman_mcclure";
  if (std::holds_alternative<std::vector<double>*>(f))
    return "a list of numbers in " + range + " (empty: none)";
  if (std::holds_alternative<double*>(f) || std::holds_alternative<float*>(f))
    return "a number in " + range;
  return "a whole number in " + range;
}

void set_setting(LocalizerConfig& config, std::string_view name,
                 const std::vector<std::string>& values) {
  const Setting* s = find_setting(name);
  if (!s) {
    throw SettingError("unknown localizer setting '" + std::string(name) +
                       "' (docs/configuration.md lists them; adit-server --help-localizer "
                       "prints them)");
  }
  const std::vector<std::string_view> items = elements(values);
  const SettingField f = s->field(config);
  if (auto* list = std::get_if<std::vector<double>*>(&f)) {
    std::vector<double> parsed;
    for (const auto item : items) parsed.push_back(parse_number(*s, item, false));
    **list = std::move(parsed);
    return;
  }
  if (items.size() != 1 || values.size() != 1) {
    std::string joined;
    for (const auto& v : values) joined += (joined.empty() ? "" : ",") + v;
    refuse(*s, joined);
  }
  const std::string_view text = items.front();
  std::visit(
      [&](auto* field) {
        using T = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<T, bool>) {
          *field = parse_switch(*s, text);
        } else if constexpr (std::is_same_v<T, RobustKernel>) {
          *field = parse_kernel(*s, text);
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          // handled above
        } else {
          const double v = parse_number(*s, text, std::is_integral_v<T>);
          if (v > static_cast<double>(std::numeric_limits<T>::max()) ||
              v < static_cast<double>(std::numeric_limits<T>::lowest()))
            refuse(*s, text);  // the table's range outgrows the field's type
          *field = static_cast<T>(v);
        }
      },
      f);
}

void apply_assignment(LocalizerConfig& config, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    throw SettingError("'" + std::string(assignment) + "': expected NAME=VALUE");
  }
  set_setting(config, trim(assignment.substr(0, eq)), {std::string(assignment.substr(eq + 1))});
}

std::string setting_value(const LocalizerConfig& config, const Setting& s) {
  LocalizerConfig copy = config;  // the table hands out mutable fields
  return std::visit(
      [](auto* field) -> std::string {
        using T = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<T, bool>) {
          return *field ? "true" : "false";
        } else if constexpr (std::is_same_v<T, RobustKernel>) {
          for (const auto& [name, k] : kKernels)
            if (k == *field) return std::string(name);
          return "?";
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          std::string out;
          for (const double v : *field) out += (out.empty() ? "" : ",") + number_text(v);
          return out;
        } else {
          return number_text(static_cast<double>(*field));
        }
      },
      s.field(copy));
}

const Setting* find_setting(std::string_view name) {
  for (const Setting& s : localizer_settings())
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace adit::localize
