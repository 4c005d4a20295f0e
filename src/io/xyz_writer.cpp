// XYZ writer: a header line naming the columns, then one point per line with absolute
// coordinates in fixed notation (micrometre digits, so 0.1 mm survives at 1e7 m).

#include <charconv>
#include <string>

#include "formats.hpp"

namespace adit::io::detail {

namespace {

void append_fixed(std::string& s, double v, int decimals) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  s.append(buf, r.ptr);
}

template <class T>
void append_shortest(std::string& s, T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

}  // namespace

void write_xyz(std::ostream& out, const PointCloud& cloud) {
  constexpr int kDecimals = 6;
  std::string s = "x y z";
  if (cloud.has_intensity()) s += " intensity";
  if (cloud.has_time()) s += " time";
  if (cloud.has_ring()) s += " ring";
  if (cloud.has_classification()) s += " classification";
  s += '\n';
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d a = cloud.absolute(i);
    for (int k = 0; k < 3; ++k) {
      if (k > 0) s += ' ';
      append_fixed(s, a[k], kDecimals);
    }
    if (cloud.has_intensity()) s += ' ', append_shortest(s, cloud.intensity[i]);
    if (cloud.has_time()) s += ' ', append_shortest(s, cloud.time[i]);
    if (cloud.has_ring()) s += ' ', append_shortest(s, cloud.ring[i]);
    if (cloud.has_classification())
      s += ' ', append_shortest(s, static_cast<unsigned>(cloud.classification[i]));
    s += '\n';
    if (s.size() > (1u << 16)) {
      out.write(s.data(), static_cast<std::streamsize>(s.size()));
      s.clear();
    }
  }
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

}  // namespace adit::io::detail
