// PLY writer: ascii, binary little- and big-endian. Coordinates are either double
// absolute coordinates (origin + offset formed in double) or float offsets with the
// origin in a "comment adit_origin X Y Z" line, which Adit's reader adds back (other
// readers see the offsets). Then intensity (float), time (double), ring (ushort) and
// classification (uchar) when present.

#include <array>
#include <type_traits>

#include "formats.hpp"
#include "ply_header.hpp"

namespace adit::io::detail {
namespace {

class VertexWriter {
 public:
  VertexWriter(const PointCloud& c, PlyEncoding e, bool dbl)
      : c_(c),
        text_(e == PlyEncoding::ascii),
        big_(e == PlyEncoding::binary_big_endian),
        dbl_(dbl) {}

  std::string header() const {
    std::string h = "ply\nformat ";
    h += text_ ? "ascii" : big_ ? "binary_big_endian" : "binary_little_endian";
    h += " 1.0\ncomment written by Adit\n";
    if (!dbl_ && !c_.origin.isZero()) {
      h += "comment adit_origin";
      for (int a = 0; a < 3; ++a) {
        h += ' ';
        append_text(h, c_.origin[a]);
      }
      h += '\n';
    }
    h += "element vertex " + std::to_string(c_.size()) + "\n";
    const char* coord = dbl_ ? "double" : "float";
    for (const char* axis : {"x", "y", "z"})
      h += std::string("property ") + coord + " " + axis + "\n";
    if (c_.has_intensity()) h += "property float intensity\n";
    if (c_.has_time()) h += "property double time\n";
    if (c_.has_ring()) h += "property ushort ring\n";
    if (c_.has_classification()) h += "property uchar classification\n";
    return h + "end_header\n";
  }

  void vertex(std::string& out, std::size_t i) {
    first_ = true;
    for (int a = 0; a < 3; ++a) {
      if (dbl_)
        put(out, c_.origin[a] + static_cast<double>(c_.points[i][a]));
      else
        put(out, c_.points[i][a]);
    }
    if (c_.has_intensity()) put(out, c_.intensity[i]);
    if (c_.has_time()) put(out, c_.time[i]);
    if (c_.has_ring()) put(out, c_.ring[i]);
    if (c_.has_classification()) put(out, c_.classification[i]);
    if (text_) out += '\n';
  }

 private:
  template <class T>
  void put(std::string& out, T v) {
    if (text_) {
      if (!first_) out += ' ';
      first_ = false;
      if constexpr (std::is_integral_v<T>)
        out += std::to_string(v);
      else
        append_text(out, v);
    } else {
      append_binary(out, v, big_);
    }
  }

  const PointCloud& c_;
  bool text_, big_, dbl_;
  bool first_ = true;
};

}  // namespace

void write_ply(std::ostream& out, const PointCloud& cloud, PlyEncoding encoding,
               bool double_coordinates) {
  VertexWriter w(cloud, encoding, double_coordinates);
  std::string body = w.header();
  for (std::size_t i = 0; i < cloud.size(); ++i) w.vertex(body, i);
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  if (!out) throw WriteError("PLY: writing " + std::to_string(cloud.size()) + " points failed");
}

}  // namespace adit::io::detail
