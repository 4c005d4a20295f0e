#include "adit/geo/georef.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace adit::geo {

namespace {

using Vectors = std::vector<Eigen::Vector3d>;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

Eigen::Vector3d centroid(const Vectors& v) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : v) c += p;
  return c / static_cast<double>(v.size());
}

/// Singular values of the centred points / sqrt(n): the RMS spread along each principal axis.
Eigen::Vector3d spreads(const Vectors& v) {
  const Eigen::Vector3d c = centroid(v);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : v) cov += (p - c) * (p - c).transpose();
  cov /= static_cast<double>(v.size());
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov);
  return svd.singularValues().cwiseMax(0.0).cwiseSqrt();
}

double rms_spread(const Vectors& v) {
  return spreads(v).norm();
}

Similarity fit_model(const Vectors& map, const Vectors& grid, GeorefModel model,
                     double site_factor) {
  switch (model) {
    case GeorefModel::rigid:
      return fit_similarity(map, grid, 1.0);
    case GeorefModel::similarity:
      return fit_similarity(map, grid, std::nullopt);
    case GeorefModel::scaled_rigid:
      return fit_similarity(map, grid, site_factor);
  }
  return {};
}

Residual residual_of(const Similarity& T, const ControlPoint& p) {
  Residual r;
  r.enh = p.grid - T(p.map);
  r.norm3d = r.enh.norm();
  return r;
}

double rms(const Vectors& m, const Vectors& g, const Similarity& T) {
  double s = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) s += (g[i] - T(m[i])).squaredNorm();
  return std::sqrt(s / static_cast<double>(m.size()));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  return m;
}

std::string unit_hint(double ratio) {
  struct Unit {
    double factor;
    const char* what;
  };
  static constexpr Unit kUnits[] = {
      {1000.0, "the grid coordinates look like millimetres (or the map like metres vs km)"},
      {0.001, "the map coordinates look like millimetres (or the grid like kilometres)"},
      {1.0 / 0.3048, "the grid coordinates look like feet"},
      {0.3048, "the map coordinates look like feet"},
      {1.0 / 0.3048006096, "the grid coordinates look like US survey feet"},
      {100.0, "the grid coordinates look like centimetres"},
      {0.01, "the map coordinates look like centimetres"}};
  for (const auto& u : kUnits) {
    if (std::abs(std::log(ratio / u.factor)) < 0.02) return std::string("; ") + u.what;
  }
  return "; check that both are in metres and that each row pairs the right points";
}

void check_geometry(const Vectors& map, const Vectors& grid, const GeorefConfig& c) {
  // Unit: the ratio of RMS spreads estimates the scale whatever the rotation or axis order.
  const double sm = rms_spread(map), sg = rms_spread(grid);
  if (!(sm > 0.0) || !(sg > 0.0))
    throw GeorefError("control points coincide (no spread in the map or the grid)");
  const double ratio = sg / sm;
  if (std::abs(ratio - 1.0) > c.max_scale_deviation)
    throw GeorefError("grid/map scale " + fmt("%.6g", ratio) + " is far from 1" + unit_hint(ratio));
  const Eigen::Vector3d s = spreads(map);
  if (s[1] < c.min_spread)
    throw GeorefError("control points are collinear: they spread only " + fmt("%.3f", s[1]) +
                      " m across their line (need " + fmt("%.2f", c.min_spread) +
                      " m); add points off the line");
  const Similarity T = fit_similarity(map, grid, std::nullopt);
  const double r = rms(map, grid, T);
  if (r > c.swap_min_rms) {
    Vectors swapped = grid;
    for (auto& g : swapped) std::swap(g.x(), g.y());
    const double r_swapped = rms(map, swapped, fit_similarity(map, swapped, std::nullopt));
    if (r_swapped * c.swap_improvement < r)
      throw GeorefError("easting and northing look swapped: the fit's RMS is " + fmt("%.3f", r) +
                        " m as given and " + fmt("%.3f", r_swapped) +
                        " m with E and N exchanged (EPSG:5186 and others list northing first)");
  }
}

bool fittable(const Vectors& map, const GeorefConfig& c) {
  return map.size() >= 3 && spreads(map)[1] >= c.min_spread;
}

}  // namespace

std::string_view model_name(GeorefModel m) {
  switch (m) {
    case GeorefModel::rigid:
      return "rigid";
    case GeorefModel::similarity:
      return "similarity";
    case GeorefModel::scaled_rigid:
      return "scaled-rigid";
  }
  return "?";
}

GeorefModel parse_model(std::string_view name) {
  if (name == "rigid") return GeorefModel::rigid;
  if (name == "similarity") return GeorefModel::similarity;
  if (name == "scaled-rigid" || name == "scaled_rigid") return GeorefModel::scaled_rigid;
  throw GeorefError("unknown georeferencing model '" + std::string(name) +
                    "' (rigid, similarity or scaled-rigid)");
}

Eigen::Matrix4d Similarity::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Similarity fit_similarity(const Vectors& map, const Vectors& grid,
                          std::optional<double> fixed_scale) {
  if (map.size() != grid.size() || map.size() < 3)
    throw GeorefError("fit_similarity needs at least 3 point pairs");
  const Eigen::Vector3d mu_m = centroid(map), mu_g = centroid(grid);
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  double var_m = 0.0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector3d a = map[i] - mu_m;
    sigma += (grid[i] - mu_g) * a.transpose();
    var_m += a.squaredNorm();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d d = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) d[2] = -1.0;
  Similarity T;
  T.rotation = svd.matrixU() * d.asDiagonal() * svd.matrixV().transpose();
  T.scale = fixed_scale ? *fixed_scale : svd.singularValues().dot(d) / var_m;
  T.translation = mu_g - T.scale * (T.rotation * mu_m);
  return T;
}

namespace {

// The control points that enter the fit (check points do not); refuses duplicate ids,
// non-finite coordinates and fewer than three.
std::vector<std::size_t> fit_points(const std::vector<ControlPoint>& points) {
  std::set<std::string> ids;
  std::vector<std::size_t> active;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!ids.insert(p.id).second) throw GeorefError("duplicate control point id '" + p.id + "'");
    if (!p.map.allFinite() || !p.grid.allFinite())
      throw GeorefError("control point '" + p.id + "' has a non-finite coordinate");
    if (!p.check) active.push_back(i);
  }
  if (active.size() < 3)
    throw GeorefError("need at least 3 control points (not counting check points), got " +
                      std::to_string(active.size()));
  return active;
}

void gather(const std::vector<ControlPoint>& points, const std::vector<std::size_t>& idx,
            Vectors& m, Vectors& g) {
  m.clear();
  g.clear();
  for (const auto i : idx) {
    m.push_back(points[i].map);
    g.push_back(points[i].grid);
  }
}

using LeaveOneOut = std::vector<std::optional<Residual>>;

// Leave-one-out residual of each point of `set`; nullopt where the rest cannot be fitted.
LeaveOneOut leave_one_out(const std::vector<ControlPoint>& points,
                          const std::vector<std::size_t>& set, const GeorefConfig& c,
                          double combined_factor) {
  LeaveOneOut loo(set.size());
  for (std::size_t k = 0; k < set.size(); ++k) {
    std::vector<std::size_t> rest = set;
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(k));
    Vectors rm, rg;
    gather(points, rest, rm, rg);
    if (!fittable(rm, c)) continue;
    loo[k] = residual_of(fit_model(rm, rg, c.model, combined_factor), points[set[k]]);
  }
  return loo;
}

// Flags the worst leave-one-out residual while it stands out of the rest's robust sigma, and
// (with exclude_outliers) drops it from `active` while a majority remains and the rest can
// still be fitted. Returns the flags; `loo` is left for the final `active`.
std::vector<bool> flag_outliers(const std::vector<ControlPoint>& points,
                                std::vector<std::size_t>& active, const GeorefConfig& c,
                                GeorefResult& res, LeaveOneOut& loo) {
  std::vector<bool> outlier(points.size(), false);
  loo = leave_one_out(points, active, c, res.site_combined_factor);
  Vectors m, g;
  while (true) {
    std::vector<double> norms;
    std::size_t worst = 0;
    double worst_norm = -1.0;
    for (std::size_t k = 0; k < active.size(); ++k) {
      if (!loo[k]) continue;
      norms.push_back(loo[k]->norm3d);
      if (loo[k]->norm3d > worst_norm) worst_norm = loo[k]->norm3d, worst = k;
    }
    res.robust_sigma = 1.4826 * median(norms);
    const bool flagged =
        worst_norm > c.outlier_sigma_factor * res.robust_sigma && worst_norm > c.outlier_floor;
    const int already = static_cast<int>(std::count(outlier.begin(), outlier.end(), true));
    if (!flagged) break;
    const bool can_drop = c.exclude_outliers && active.size() > 3 &&
                          2 * (already + 1) < static_cast<int>(active.size() + already);
    outlier[active[worst]] = true;
    if (!can_drop) break;  // flagged, but kept in the fit
    const std::size_t dropped = active[worst];
    active.erase(active.begin() + static_cast<std::ptrdiff_t>(worst));
    gather(points, active, m, g);
    if (!fittable(m, c)) {  // dropping it leaves the rest degenerate: keep it in the fit
      active.insert(active.begin() + static_cast<std::ptrdiff_t>(worst), dropped);
      break;
    }
    loo = leave_one_out(points, active, c, res.site_combined_factor);
  }
  return outlier;
}

// Every point's residual against the final fit, and the RMS figures.
void add_residuals(const std::vector<ControlPoint>& points, const std::vector<std::size_t>& active,
                   const std::vector<bool>& outlier, const LeaveOneOut& loo, GeorefResult& res) {
  double fit2 = 0.0, h2 = 0.0, v2 = 0.0, loo2 = 0.0, check2 = 0.0;
  int nloo = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    ControlPointResult r;
    r.id = points[i].id;
    r.check = points[i].check;
    r.outlier = outlier[i];
    r.residual = residual_of(res.T_grid_map, points[i]);
    const auto it = std::find(active.begin(), active.end(), i);
    if (it != active.end()) {
      r.leave_one_out = loo[static_cast<std::size_t>(it - active.begin())];
      fit2 += r.residual.enh.squaredNorm();
      h2 += r.residual.enh.head<2>().squaredNorm();
      v2 += r.residual.enh.z() * r.residual.enh.z();
      if (r.leave_one_out) loo2 += r.leave_one_out->norm3d * r.leave_one_out->norm3d, ++nloo;
      ++res.fitted_points;
    } else {
      r.leave_one_out = r.residual;  // not in the final fit: its residual is already held out
      if (r.check) check2 += r.residual.enh.squaredNorm(), ++res.check_points;
    }
    if (r.outlier) ++res.outliers;
    res.points.push_back(r);
  }
  const double n = res.fitted_points;
  res.rms_fit = std::sqrt(fit2 / n);
  res.rms_horizontal = std::sqrt(h2 / n);
  res.rms_vertical = std::sqrt(v2 / n);
  res.rms_leave_one_out = nloo ? std::sqrt(loo2 / nloo) : 0.0;
  res.rms_check = res.check_points ? std::sqrt(check2 / res.check_points) : 0.0;
}

}  // namespace

GeorefResult fit_georef(const std::vector<ControlPoint>& points, const Crs& crs,
                        const GeorefConfig& c) {
  std::vector<std::size_t> active = fit_points(points);
  Vectors m, g;
  gather(points, active, m, g);
  check_geometry(m, g, c);

  GeorefResult res;
  res.model = c.model;
  res.site_grid = centroid(g);
  res.site_point_scale = crs.point_scale(res.site_grid);
  res.site_elevation_factor = crs.elevation_factor(res.site_grid);
  res.site_combined_factor = res.site_point_scale * res.site_elevation_factor;

  LeaveOneOut loo;
  const std::vector<bool> outlier = flag_outliers(points, active, c, res, loo);
  gather(points, active, m, g);
  res.T_grid_map = fit_model(m, g, c.model, res.site_combined_factor);
  res.scale_ppm = (res.T_grid_map.scale - 1.0) * 1e6;
  add_residuals(points, active, outlier, loo, res);
  return res;
}

}  // namespace adit::geo
