// adit-map georef CLOUD --gcps FILE --crs CRS: fit the mapping frame to the grid from
// ground control points, report residuals, optionally apply the fit to the cloud and
// its mapping trajectory.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "adit/fixed.hpp"
#include "adit/geo/georef.hpp"
#include "adit/geo/wkt.hpp"
#include "adit/io/atomic_write.hpp"
#include "adit/io/read.hpp"
#include "adit/io/tum.hpp"
#include "adit/io/write.hpp"
#include "commands.hpp"

namespace adit::map_tools {
namespace {

struct GeorefOptions {
  std::string cloud;
  std::string gcps;
  std::string crs;
  std::string model = "similarity";
  std::string report;
  std::string residuals_csv;  // default: REPORT with .csv
  std::string check;          // comma-separated ids
  std::string apply;
  std::string trajectory;
  std::string trajectory_out;
  double outlier_floor = 0.05;
  double outlier_sigma = 3.0;
};

using adit::fixed;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::ReadError(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json residual_json(const geo::Residual& r) {
  return {{"dE", r.enh.x()}, {"dN", r.enh.y()}, {"dH", r.enh.z()}, {"d3d", r.norm3d}};
}

nlohmann::json report_json(const GeorefOptions& o, const geo::Crs& crs, const geo::GeorefResult& r,
                           const geo::GeorefConfig& c) {
  const auto& T = r.T_grid_map;
  const Eigen::Quaterniond q(T.rotation);
  const double yaw = std::atan2(T.rotation(1, 0), T.rotation(0, 0)) * 180.0 / M_PI;
  nlohmann::json matrix = nlohmann::json::array();
  const Eigen::Matrix4d m = T.matrix();
  for (int i = 0; i < 4; ++i) matrix.push_back({m(i, 0), m(i, 1), m(i, 2), m(i, 3)});
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : r.points) {
    nlohmann::json j{{"id", p.id},
                     {"role", p.check ? "check" : (p.outlier ? "outlier" : "control")},
                     {"outlier", p.outlier},
                     {"residual", residual_json(p.residual)}};
    j["leave_one_out"] = p.leave_one_out ? residual_json(*p.leave_one_out) : nlohmann::json();
    points.push_back(j);
  }
  return {{"crs", {{"code", crs.code()}, {"name", crs.name()}}},
          {"gcps_file", o.gcps},
          {"cloud", o.cloud},
          {"model", geo::model_name(r.model)},
          {"T_grid_map",
           {{"scale", T.scale},
            {"scale_ppm", r.scale_ppm},
            {"rotation_quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
            {"yaw_deg", yaw},
            {"translation", {T.translation.x(), T.translation.y(), T.translation.z()}},
            {"matrix", matrix}}},
          {"site",
           {{"grid", {r.site_grid.x(), r.site_grid.y(), r.site_grid.z()}},
            {"point_scale", r.site_point_scale},
            {"elevation_factor", r.site_elevation_factor},
            {"combined_scale_factor", r.site_combined_factor},
            {"convergence_deg", crs.convergence_deg(r.site_grid)}}},
          {"rms",
           {{"fit_3d", r.rms_fit},
            {"fit_horizontal", r.rms_horizontal},
            {"fit_vertical", r.rms_vertical},
            {"leave_one_out_3d", r.rms_leave_one_out},
            {"check_3d", r.check_points ? nlohmann::json(r.rms_check) : nlohmann::json()}}},
          {"counts",
           {{"fitted", r.fitted_points}, {"check", r.check_points}, {"outliers", r.outliers}}},
          {"outlier_rule",
           {{"sigma_factor", c.outlier_sigma_factor},
            {"floor_m", c.outlier_floor},
            {"robust_sigma_m", r.robust_sigma},
            {"excluded_from_fit", c.exclude_outliers}}},
          {"points", points}};
}

void residual_csv(std::ostream& out, const geo::GeorefResult& r) {
  out << "id,role,dE,dN,dH,d3d,loo_dE,loo_dN,loo_dH,loo_d3d\n";
  for (const auto& p : r.points) {
    out << p.id << ',' << (p.check ? "check" : (p.outlier ? "outlier" : "control"));
    for (int k = 0; k < 3; ++k) out << ',' << fixed(p.residual.enh[k], 4);
    out << ',' << fixed(p.residual.norm3d, 4);
    for (int k = 0; k < 4; ++k) {
      out << ',';
      if (p.leave_one_out)
        out << fixed(k < 3 ? p.leave_one_out->enh[k] : p.leave_one_out->norm3d, 4);
    }
    out << '\n';
  }
}

void write_residual_csv(const std::string& path, const geo::GeorefResult& r) {
  io::write_atomically(path, [&](std::ostream& out) { residual_csv(out, r); });
}

void print_report(const geo::Crs& crs, const geo::GeorefResult& r) {
  std::cout << "georef: " << crs.code() << " (" << crs.name() << "), model "
            << geo::model_name(r.model) << '\n'
            << "  scale       " << fixed(r.T_grid_map.scale, 9) << " (" << fixed(r.scale_ppm, 1)
            << " ppm; site combined factor " << fixed((r.site_combined_factor - 1) * 1e6, 1)
            << " ppm = point scale " << fixed((r.site_point_scale - 1) * 1e6, 1) << " + elevation "
            << fixed((r.site_elevation_factor - 1) * 1e6, 1) << ")\n"
            << "  points      " << r.fitted_points << " fitted, " << r.check_points << " check, "
            << r.outliers << " outliers\n"
            << "  rms         3d " << fixed(r.rms_fit, 4) << " m, horizontal "
            << fixed(r.rms_horizontal, 4) << " m, vertical " << fixed(r.rms_vertical, 4)
            << " m, leave-one-out " << fixed(r.rms_leave_one_out, 4) << " m";
  if (r.check_points) std::cout << ", check " << fixed(r.rms_check, 4) << " m";
  std::cout << "\n\n  id            role        dE       dN       dH       3d   loo 3d\n";
  for (const auto& p : r.points) {
    char line[160];
    std::snprintf(line, sizeof line, "  %-12s  %-8s %8.4f %8.4f %8.4f %8.4f %8s\n",
                  p.id.substr(0, 12).c_str(),
                  p.check ? "check" : (p.outlier ? "OUTLIER" : "control"), p.residual.enh.x(),
                  p.residual.enh.y(), p.residual.enh.z(), p.residual.norm3d,
                  p.leave_one_out ? fixed(p.leave_one_out->norm3d, 4).c_str() : "-");
    std::cout << line;
  }
}

// Applies grid = s R map + t to absolute coordinates; the new origin is the transformed
// old origin rounded to whole metres, offsets are formed in double and rounded once.
PointCloud apply_to_cloud(const PointCloud& in, const geo::Similarity& T, const geo::Crs& crs) {
  PointCloud out = in;
  const Eigen::Vector3d t0 = T(in.origin);
  out.origin = t0.array().round().matrix();
  const Eigen::Matrix3d sr = T.scale * T.rotation;
  const Eigen::Vector3d shift = t0 - out.origin;
  for (std::size_t i = 0; i < in.points.size(); ++i)
    out.points[i] = (sr * in.points[i].cast<double>() + shift).cast<float>();
  out.crs.epsg = crs.epsg();
  out.crs.wkt = geo::to_wkt(crs);
  return out;
}

Trajectory apply_to_trajectory(const Trajectory& in, const geo::Similarity& T) {
  Trajectory out = in;
  for (auto& p : out.poses) {
    const Eigen::Vector3d pos = T(p.T.translation());
    p.T.linear() = T.rotation * p.T.linear();
    p.T.translation() = pos;
  }
  return out;
}

int run_georef(const GeorefOptions& o) {
  const geo::Crs crs = geo::Crs::parse(o.crs);
  geo::GeorefConfig c;
  c.model = geo::parse_model(o.model);
  c.outlier_floor = o.outlier_floor;
  c.outlier_sigma_factor = o.outlier_sigma;
  auto points = geo::parse_control_points(read_text(o.gcps), o.gcps);
  if (!o.check.empty()) {
    std::set<std::string> wanted;
    std::stringstream s(o.check);
    for (std::string id; std::getline(s, id, ',');)
      if (!id.empty()) wanted.insert(id);
    for (auto& p : points)
      if (wanted.erase(p.id)) p.check = true;
    if (!wanted.empty())
      throw CLI::ValidationError("--check", "no control point with id '" + *wanted.begin() + "'");
  }
  const io::ReadResult cloud = io::read_cloud(o.cloud);
  const geo::GeorefResult r = geo::fit_georef(points, crs, c);
  print_report(crs, r);

  nlohmann::json report = report_json(o, crs, r, c);
  report["cloud_points"] = cloud.cloud.size();
  const std::string csv = o.residuals_csv.empty()
                              ? std::filesystem::path(o.report).replace_extension(".csv").string()
                              : o.residuals_csv;
  write_residual_csv(csv, r);
  report["residuals_csv"] = csv;
  if (!o.apply.empty()) {
    const PointCloud grid_cloud = apply_to_cloud(cloud.cloud, r.T_grid_map, crs);
    io::write_cloud(o.apply, grid_cloud);
    report["applied"] = {{"cloud", o.apply}};
    std::cout << "\n  wrote " << grid_cloud.size() << " georeferenced points to " << o.apply
              << '\n';
  }
  if (!o.trajectory.empty()) {
    const Trajectory traj = apply_to_trajectory(io::read_tum(o.trajectory), r.T_grid_map);
    io::write_tum(o.trajectory_out, traj);
    report["applied"]["trajectory"] = o.trajectory_out;
    std::cout << "  wrote " << traj.size() << " georeferenced poses to " << o.trajectory_out
              << '\n';
  }
  io::write_atomically(o.report, [&](std::ostream& out) { out << report.dump(2) << '\n'; });
  std::cout << "  report " << o.report << ", residuals " << csv << '\n';
  return ok;
}

}  // namespace

void add_georef_command(CLI::App& app) {
  auto o = std::make_shared<GeorefOptions>();
  auto* cmd = app.add_subcommand(
      "georef",
      "Fit the mapping frame to a grid from ground control points (CSV id,x,y,z,E,N,H[,check]) "
      "and report per-point, leave-one-out and check-point residuals; --apply writes the "
      "georeferenced cloud (LAS with the CRS) and --trajectory transforms the mapping "
      "trajectory with it.");
  cmd->add_option("cloud", o->cloud, "the mapping run's cloud (map frame)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--gcps", o->gcps, "ground control CSV")->required()->check(CLI::ExistingFile);
  cmd->add_option("--crs", o->crs, "EPSG:5186, EPSG:326NN, utm:52N, tm:lat0=..,lon0=..,...")
      ->required();
  cmd->add_option("--model", o->model, "rigid, similarity (default) or scaled-rigid");
  cmd->add_option("-o,--output", o->report, "report JSON")->required();
  cmd->add_option("--residuals-csv", o->residuals_csv, "residual CSV (default: REPORT.csv)");
  cmd->add_option("--check", o->check, "ids of held-out check points, comma-separated");
  cmd->add_option("--apply", o->apply, "write the georeferenced cloud here (.las, .ply, ...)");
  auto* traj = cmd->add_option("--trajectory", o->trajectory, "mapping trajectory (TUM)")
                   ->check(CLI::ExistingFile);
  auto* traj_out =
      cmd->add_option("--trajectory-out", o->trajectory_out, "georeferenced trajectory (TUM)");
  traj->needs(traj_out);
  traj_out->needs(traj);
  cmd->add_option("--outlier-floor", o->outlier_floor,
                  "m; leave-one-out residuals below it are never outliers (default 0.05)");
  cmd->add_option("--outlier-sigma", o->outlier_sigma,
                  "outlier when leave-one-out residual > this x robust sigma (default 3)");
  cmd->callback([o] {
    const int rc = run_georef(*o);
    if (rc != ok) throw CLI::RuntimeError(rc);
  });
}

}  // namespace adit::map_tools
