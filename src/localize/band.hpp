#pragma once
// The verification band of one call (private to the Localizer): predicted from the measured
// residuals of scan and map, widened to what the best fit shows when its residuals fill the
// predicted band. The fine ICP's robust kernel follows the band (they were calibrated
// together at the configured distance).

#include "adit/localize/localizer_config.hpp"
#include "adit/localize/result.hpp"
#include "adit/registration/surface_stats.hpp"

namespace adit::localize::detail {

/// The widest band a call may use: max_band_cells of the map's cell, at least `base`.
double max_band(const LocalizerConfig& c, double base);

/// Sets `c`'s band, and its kernel scale to `kernel_base` x band / base.
void set_band(LocalizerConfig& c, double base, double kernel_base, double band);

/// The call's band from the measured residuals of scan and map, set in `c`; what was
/// measured and the band chosen.
Measured adopt_band(const registration::SurfaceStats& scan, const registration::SurfaceStats& map,
                    LocalizerConfig& c);

}  // namespace adit::localize::detail
