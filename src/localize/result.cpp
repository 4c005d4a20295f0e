#include "adit/localize/result.hpp"

namespace adit::localize {

std::string_view reason_name(Reason r) {
  switch (r) {
    case Reason::none:
      return "none";
    case Reason::ambiguous:
      return "ambiguous";
    case Reason::degenerate:
      return "degenerate";
    case Reason::no_overlap:
      return "no_overlap";
    case Reason::too_few_points:
      return "too_few_points";
    case Reason::timeout:
      return "timeout";
  }
  return "unknown";
}

}  // namespace adit::localize
