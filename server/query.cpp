#include "query.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "problem.hpp"

namespace adit::server {
namespace {

[[noreturn]] void bad(const std::string& detail) {
  throw HttpError(http::status::bad_request, detail);
}

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string decode(std::string_view s, bool plus_is_space) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%') {
      if (i + 2 >= s.size()) bad("truncated percent-escape in URL");
      const int h = hex(s[i + 1]), l = hex(s[i + 2]);
      if (h < 0 || l < 0) bad("bad percent-escape '" + std::string(s.substr(i, 3)) + "' in URL");
      out.push_back(static_cast<char>(h * 16 + l));
      i += 2;
    } else if (plus_is_space && s[i] == '+') {
      out.push_back(' ');
    } else {
      out.push_back(s[i]);
    }
  }
  if (out.find('\0') != std::string::npos) bad("NUL byte in URL");
  return out;
}

bool parse_bool(const std::string& v, const std::string& name) {
  if (v == "true" || v == "1" || v.empty()) return true;
  if (v == "false" || v == "0") return false;
  bad(name + "='" + v + "': expected true or false");
}

template <class T>
T parse_int(const std::string& v, const std::string& name, T lo, T hi) {
  T value{};
  const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), value);
  if (v.empty() || ec != std::errc() || p != v.data() + v.size() || value < lo || value > hi) {
    bad(name + "='" + v + "': expected an integer from " + std::to_string(lo) + " to " +
        std::to_string(hi));
  }
  return value;
}

double parse_double(std::string_view v, const std::string& name) {
  while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
  while (!v.empty() && v.back() == ' ') v.remove_suffix(1);
  double value = 0;
  const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), value);
  if (v.empty() || ec != std::errc() || p != v.data() + v.size() || !std::isfinite(value)) {
    bad(name + ": '" + std::string(v) + "' is not a finite number");
  }
  return value;
}

localize::Prior make_prior(const double (&v)[4]) {
  for (const double x : v)
    if (!std::isfinite(x)) bad("prior: E, N, H and R must be finite numbers (grid metres)");
  if (!(v[3] > 0)) bad("prior: the radius R must be positive (metres)");
  localize::Prior p;
  p.grid = Eigen::Vector3d(v[0], v[1], v[2]);
  p.radius_m = v[3];
  return p;
}

localize::Prior parse_prior(const std::string& text) {
  double v[4];
  std::size_t start = 0;
  for (int i = 0; i < 4; ++i) {
    const std::size_t comma = text.find(',', start);
    if ((i < 3) == (comma == std::string::npos)) {
      bad("prior='" + text + "': expected four numbers E,N,H,R (grid metres and a radius)");
    }
    const std::string_view field =
        std::string_view(text).substr(start, i < 3 ? comma - start : std::string::npos);
    v[i] = parse_double(field, "prior");
    start = comma + 1;
  }
  return make_prior(v);
}

io::Format parse_format_name(const std::string& v) {
  const auto f = io::parse_format(v);
  if (!f) bad("format='" + v + "': expected las, laz, pcd, ply, xyz (or csv, txt, pts, e57)");
  return *f;
}

void apply_one(const std::string& key, const std::string& value, LocalizeRequest& r) {
  auto& o = r.options;
  if (key == "gravity_aligned") {
    o.gravity_aligned = parse_bool(value, key);
  } else if (key == "prior") {
    o.prior = parse_prior(value);
  } else if (key == "zone") {
    if (value.empty()) bad("zone: empty name");
    o.zone = value;
  } else if (key == "max_hypotheses") {
    o.max_hypotheses = parse_int<int>(value, key, 1, 100);
  } else if (key == "timeout_ms") {
    o.timeout_ms = parse_int<int>(value, key, 1, 600000);
  } else if (key == "seed") {
    o.seed = parse_int<std::uint64_t>(value, key, 0, UINT64_MAX);
  } else if (key == "tolerance_m") {
    o.tolerance_m = parse_double(value, key);
    if (!(o.tolerance_m > 0)) bad("tolerance_m must be positive");
  } else if (key == "tolerance_deg") {
    o.tolerance_deg = parse_double(value, key);
    if (!(o.tolerance_deg > 0)) bad("tolerance_deg must be positive");
  } else if (key == "format") {
    r.format = parse_format_name(value);
  } else {
    bad("unknown option '" + key +
        "'; known: gravity_aligned, prior, zone, max_hypotheses, timeout_ms, seed, tolerance_m, "
        "tolerance_deg, format");
  }
}

}  // namespace

Target parse_target(std::string_view target) {
  Target t;
  const auto q = target.find('?');
  t.path = decode(target.substr(0, q), false);
  if (q == std::string_view::npos) return t;
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    rest.remove_prefix(amp == std::string_view::npos ? rest.size() : amp + 1);
    if (pair.empty()) continue;
    const auto eq = pair.find('=');
    t.query.emplace_back(decode(pair.substr(0, eq), true),
                         eq == std::string_view::npos ? "" : decode(pair.substr(eq + 1), true));
  }
  return t;
}

void apply_query(const std::vector<std::pair<std::string, std::string>>& query,
                 LocalizeRequest& request) {
  for (const auto& [key, value] : query) apply_one(key, value, request);
}

void apply_options_json(std::string_view text, LocalizeRequest& request) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number beyond double (1e400)
    bad(std::string("options: not valid JSON: ") + e.what());
  }
  if (!j.is_object()) bad("options: expected a JSON object");
  for (const auto& [key, value] : j.items()) {
    if (key == "prior") {
      if (value.is_string()) {
        request.options.prior = parse_prior(value.get<std::string>());
      } else if (value.is_array() && value.size() == 4 &&
                 std::all_of(value.begin(), value.end(),
                             [](const auto& x) { return x.is_number(); })) {
        double v[4];
        for (int i = 0; i < 4; ++i) v[i] = value[static_cast<std::size_t>(i)].get<double>();
        request.options.prior = make_prior(v);
      } else {
        bad("options: prior must be [E, N, H, R] (four numbers) or \"E,N,H,R\"");
      }
    } else if (key == "gravity_aligned") {
      if (!value.is_boolean()) bad("options: gravity_aligned must be true or false");
      request.options.gravity_aligned = value.get<bool>();
    } else if (key == "zone" || key == "format") {
      if (!value.is_string()) bad("options: " + key + " must be a string");
      apply_one(key, value.get<std::string>(), request);
    } else if (key == "max_hypotheses" || key == "timeout_ms" || key == "seed") {
      if (!value.is_number_integer()) bad("options: " + key + " must be an integer");
      apply_one(key, value.dump(), request);
    } else if (key == "tolerance_m" || key == "tolerance_deg") {
      if (!value.is_number()) bad("options: " + key + " must be a number");
      apply_one(key, value.dump(), request);
    } else {
      apply_one(key, "", request);  // throws: unknown option
    }
  }
}

}  // namespace adit::server
