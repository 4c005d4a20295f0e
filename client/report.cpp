#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "adit/fixed.hpp"

namespace adit::client {
namespace {

using nlohmann::json;

std::string fmt(const json& v, int decimals) {
  return v.is_number() ? adit::fixed(v.get<double>(), decimals) : "n/a";
}

std::string str(const json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

std::string sigma(const json& cov, int i, double scale, int decimals) {
  if (!cov.is_array() || cov.size() != 6) return "n/a";
  const json& v = cov[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)];
  if (!v.is_number()) return "unbounded";
  return fmt(json(std::sqrt(std::max(0.0, v.get<double>())) * scale), decimals);
}

void print_grid(std::ostream& out, const json& p, const char* indent) {
  out << indent << "grid        E " << fmt(p["easting"], 3) << "  N " << fmt(p["northing"], 3)
      << "  H " << fmt(p["height"], 3) << " m  (" << str(p, "crs") << ", height "
      << str(p, "height_datum") << ")\n";
  out << indent << "geographic  lat " << fmt(p["latitude"], 8) << "  lon " << fmt(p["longitude"], 8)
      << " deg\n";
  out << indent << "heading     grid " << fmt(p["heading_grid_deg"], 2) << " deg, true "
      << fmt(p["heading_true_deg"], 2) << " deg (convergence " << fmt(p["convergence_deg"], 4)
      << " deg)\n";
}

}  // namespace

void print_result(std::ostream& out, const json& r) {
  const bool localized = r.value("localized", false);
  out << "map         " << str(r, "map") << " (version " << str(r, "map_version") << ")\n";
  out << "localized   " << (localized ? "yes" : "NO");
  if (!localized && r.contains("reason") && r["reason"].is_string()) {
    out << " (" << r["reason"].get<std::string>() << ")";
  }
  out << "\n";
  if (!str(r, "detail").empty()) out << "detail      " << str(r, "detail") << "\n";
  if (localized && r.contains("pose_crs")) print_grid(out, r["pose_crs"], "");
  if (r.contains("quality")) {
    const json& q = r["quality"];
    out << "quality     inlier RMSE " << fmt(q["inlier_rmse_m"], 3) << " m, fitness "
        << fmt(q["fitness"], 3) << ", inliers " << q.value("inliers", 0) << "\n";
    const json& cov = q.contains("covariance") ? q["covariance"] : json();
    out << "1-sigma     x " << sigma(cov, 0, 1, 3) << "  y " << sigma(cov, 1, 1, 3) << "  z "
        << sigma(cov, 2, 1, 3) << " m;  roll " << sigma(cov, 3, 180 / M_PI, 2) << "  pitch "
        << sigma(cov, 4, 180 / M_PI, 2) << "  yaw " << sigma(cov, 5, 180 / M_PI, 2) << " deg\n";
    if (q.contains("degenerate_directions") && !q["degenerate_directions"].empty()) {
      out << "degenerate ";
      for (const auto& d : q["degenerate_directions"]) out << " " << d.get<std::string>();
      out << "  (poorly constrained)\n";
    }
  }
  const std::size_t n = r.contains("hypotheses") ? r["hypotheses"].size() : 0;
  out << "ambiguity   ratio " << fmt(r["ambiguity_ratio"], 3) << " (2nd/1st score), " << n
      << " hypothes" << (n == 1 ? "is" : "es") << "\n";
  if (!localized) {
    for (const auto& h : r.value("hypotheses", json::array())) {
      const json& p = h["pose_map"]["position"];
      out << "  #" << h.value("rank", 0) << "  map x " << fmt(p[0], 2) << " y " << fmt(p[1], 2)
          << " z " << fmt(p[2], 2) << "  score " << fmt(h["score"], 3) << "  fitness "
          << fmt(h["fitness"], 3) << "\n";
    }
  }
  if (r.contains("pose_latest_crs") && r["pose_latest_crs"].is_object() && localized) {
    out << "latest pose (t " << fmt(r["pose_latest_crs"]["t"], 3) << " s, "
        << r.value("trajectory_crs", json::array()).size() << " trajectory poses):\n";
    print_grid(out, r["pose_latest_crs"]["pose_crs"], "  ");
  }
  if (r.contains("timing_ms") && r["timing_ms"].is_object()) {
    out << "timing      total " << fmt(r["timing_ms"]["total"], 1) << " ms (";
    bool first = true;
    for (const auto& [stage, ms] : r["timing_ms"].items()) {
      if (stage == "total") continue;
      out << (first ? "" : ", ") << stage << " " << fmt(ms, 1);
      first = false;
    }
    out << ")\n";
  }
}

void print_maps(std::ostream& out, const json& maps) {
  const json list = maps.value("maps", json::array());
  if (list.empty()) {
    out << "no maps loaded\n";
    return;
  }
  for (const auto& m : list) {
    out << str(m, "name") << "  version " << str(m, "version");
    if (m.contains("crs")) {
      const json& c = m["crs"];
      out << "  crs "
          << (c.is_string()   ? c.get<std::string>()
              : c.is_object() ? c.value("code", c.dump())
                              : c.dump());
    }
    out << "\n";
  }
}

std::string describe_problem(int status, const std::string& body) {
  std::string out = "HTTP " + std::to_string(status);
  try {
    const json p = json::parse(body);
    if (p.contains("title")) out += " " + p["title"].get<std::string>();
    if (p.contains("detail")) out += ": " + p["detail"].get<std::string>();
  } catch (const std::exception&) {
    if (!body.empty()) out += ": " + body.substr(0, 300);
  }
  return out;
}

}  // namespace adit::client
