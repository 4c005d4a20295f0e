#include "band.hpp"

#include <algorithm>
#include <cmath>

namespace adit::localize::detail {

double max_band(const LocalizerConfig& c, double base) {
  return std::max(base, c.max_band_cells * c.coarse.voxel_size);
}

void set_band(LocalizerConfig& c, double base, double kernel_base, double band) {
  c.verification.distance = band;
  c.icp.min_step = c.icp_min_step_band_share * band;
  if (base > 0) c.icp_fine_kernel_scale = kernel_base * band / base;
}

Measured adopt_band(const registration::SurfaceStats& scan, const registration::SurfaceStats& map,
                    LocalizerConfig& c) {
  Measured m;
  m.scan_spacing_m = scan.spacing_m;
  m.scan_noise_m = scan.noise_m;
  m.map_noise_m = map.noise_m;
  m.scan_residual_m = scan.residual_m;
  m.map_residual_m = map.residual_m;
  m.fit_sigma_m = registration::fit_sigma(scan, map);
  const double base = c.verification.distance;
  double band = base;
  if (base > 0 && std::isfinite(m.fit_sigma_m) && m.fit_sigma_m > 0)
    band = std::clamp(c.band_sigmas * m.fit_sigma_m, base, max_band(c, base));
  set_band(c, base, c.icp_fine_kernel_scale, band);
  m.band_m = band;
  return m;
}

}  // namespace adit::localize::detail
