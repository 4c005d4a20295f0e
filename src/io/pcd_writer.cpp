// PCD writer: ascii, binary, binary_compressed. Coordinates are F 4 offsets when the
// cloud's origin is zero (they are then absolute), else F 8 absolute coordinates
// formed in double; then intensity F 4, time F 8, ring U 2 and label U 4 when present.

#include <lzf.h>

#include <functional>
#include <limits>

#include "formats.hpp"
#include "scalar_value.hpp"

namespace adit::io::detail {
namespace {

struct OutField {
  const char* name;
  char type;
  int size;
  // Appends point i's value in binary (little-endian) or as text.
  std::function<void(std::string&, std::size_t, bool)> put;
};

template <class T, class Get>
OutField field(const char* name, char type, Get get) {
  return {name, type, sizeof(T), [get](std::string& out, std::size_t i, bool text) {
            const T v = static_cast<T>(get(i));
            if (text)
              append_text(out, v);
            else
              append_binary(out, v);
          }};
}

std::vector<OutField> fields_of(const PointCloud& c) {
  std::vector<OutField> f;
  if (c.origin.isZero()) {
    for (int a = 0; a < 3; ++a)
      f.push_back(field<float>(a == 0   ? "x"
                               : a == 1 ? "y"
                                        : "z",
                               'F', [&c, a](std::size_t i) { return c.points[i][a]; }));
  } else {
    for (int a = 0; a < 3; ++a)
      f.push_back(field<double>(a == 0   ? "x"
                                : a == 1 ? "y"
                                         : "z",
                                'F', [&c, a](std::size_t i) {
                                  return c.origin[a] + static_cast<double>(c.points[i][a]);
                                }));
  }
  if (c.has_intensity())
    f.push_back(field<float>("intensity", 'F', [&c](std::size_t i) { return c.intensity[i]; }));
  if (c.has_time())
    f.push_back(field<double>("time", 'F', [&c](std::size_t i) { return c.time[i]; }));
  if (c.has_ring())
    f.push_back(field<std::uint16_t>("ring", 'U', [&c](std::size_t i) { return c.ring[i]; }));
  if (c.has_classification())
    f.push_back(
        field<std::uint32_t>("label", 'U', [&c](std::size_t i) { return c.classification[i]; }));
  return f;
}

std::string header(const std::vector<OutField>& f, std::size_t n, PcdEncoding e) {
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& x : f) h += std::string(" ") + x.name;
  h += "\nSIZE";
  for (const auto& x : f) h += " " + std::to_string(x.size);
  h += "\nTYPE";
  for (const auto& x : f) h += std::string(" ") + x.type;
  h += "\nCOUNT";
  for (std::size_t i = 0; i < f.size(); ++i) h += " 1";
  h += "\nWIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
       std::to_string(n) + "\nDATA ";
  h += e == PcdEncoding::ascii    ? "ascii"
       : e == PcdEncoding::binary ? "binary"
                                  : "binary_compressed";
  return h + "\n";
}

}  // namespace

void write_pcd(std::ostream& out, const PointCloud& cloud, PcdEncoding encoding) {
  const auto fields = fields_of(cloud);
  const std::size_t n = cloud.size();
  std::string body;
  if (encoding == PcdEncoding::ascii) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < fields.size(); ++k) {
        if (k) body += ' ';
        fields[k].put(body, i, true);
      }
      body += '\n';
    }
  } else if (encoding == PcdEncoding::binary) {
    for (std::size_t i = 0; i < n; ++i)
      for (const auto& f : fields) f.put(body, i, false);
  } else {
    std::string raw;  // field-major: every point's field 0, then field 1, ...
    for (const auto& f : fields)
      for (std::size_t i = 0; i < n; ++i) f.put(raw, i, false);
    if (raw.size() > std::numeric_limits<std::uint32_t>::max() / 2)
      throw WriteError("PCD binary_compressed: " + std::to_string(raw.size()) +
                       " bytes of points exceed LZF's 32-bit sizes; write binary instead");
    std::string packed(raw.size() + raw.size() / 16 + 64, '\0');
    unsigned size = 0;
    if (!raw.empty()) {
      size = lzf_compress(raw.data(), static_cast<unsigned>(raw.size()), packed.data(),
                          static_cast<unsigned>(packed.size()));
      if (size == 0) throw WriteError("PCD binary_compressed: LZF compression failed");
    }
    append_binary(body, static_cast<std::uint32_t>(size));
    append_binary(body, static_cast<std::uint32_t>(raw.size()));
    body.append(packed.data(), size);
  }
  const std::string h = header(fields, n, encoding);
  out.write(h.data(), static_cast<std::streamsize>(h.size()));
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  if (!out) throw WriteError("PCD: writing " + std::to_string(n) + " points failed");
}

}  // namespace adit::io::detail
