#pragma once
// Request targets and localize options: the path and percent-decoded query of a
// target, and LocalizeOptions from query parameters or an options JSON part. Strict:
// unknown names and bad values throw HttpError 400 saying which and why.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adit/io/format.hpp"
#include "adit/localize/localizer.hpp"

namespace adit::server {

struct Target {
  std::string path;                                        ///< percent-decoded
  std::vector<std::pair<std::string, std::string>> query;  ///< in order, percent-decoded
};

/// Splits "/a/b?x=1&y=2"; throws HttpError 400 on bad percent-encoding or a NUL byte.
Target parse_target(std::string_view target);

/// What a localize request asks for besides the bytes.
struct LocalizeRequest {
  localize::LocalizeOptions options;
  std::optional<io::Format> format;  ///< overrides detection
};

/// Applies gravity_aligned, prior=E,N,H,R, zone, max_hypotheses, timeout_ms, seed,
/// tolerance_m, tolerance_deg and format; throws HttpError 400.
void apply_query(const std::vector<std::pair<std::string, std::string>>& query,
                 LocalizeRequest& request);

/// The same fields as a JSON object (prior as [E, N, H, R] or "E,N,H,R"); throws HttpError 400.
void apply_options_json(std::string_view text, LocalizeRequest& request);

}  // namespace adit::server
