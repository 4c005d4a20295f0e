#include "las_header.hpp"

#include <cmath>

#include "las_layout.hpp"

namespace adit::io::detail::las {

namespace {

template <class T>
T read_at(ByteReader& r, std::size_t offset, const char* what) {
  r.seek(offset, what);
  return r.read<T>(what);
}

}  // namespace

[[noreturn]] void refuse_laz(const std::string& name, const std::string& why) {
  throw UnsupportedFormat(name + ": this is LAZ (compressed LAS; " + why +
                          "), which Adit cannot read: no LAZ library is available. Decompress "
                          "it to LAS first (e.g. `laszip -i in.laz -o out.las` or `pdal "
                          "translate in.laz out.las`)");
}

std::string_view fixed_string(std::span<const std::byte> s) {
  std::string_view v = as_chars(s);
  return v.substr(0, v.find('\0'));
}

std::string printable(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return out;
}

Header read_header(ByteReader& r) {
  const std::string& name = r.name();
  if (r.size() < 4 || as_chars(r.data().first(4)) != kSignature)
    fail(name, "not a LAS file: the signature is not 'LASF'");
  if (r.size() > hdr::point_format &&
      (static_cast<unsigned>(r.data()[hdr::point_format]) & 0xC0u) != 0)
    refuse_laz(name, "point data record format byte has bit 7 or 6 set");
  Header h;
  const int major = read_at<std::uint8_t>(r, hdr::version_major, "LAS version");
  h.minor = r.read<std::uint8_t>("LAS version");
  if (major != 1 || h.minor > 4)
    fail(name, "LAS version " + std::to_string(major) + "." + std::to_string(h.minor) +
                   " is not supported (LAS 1.0-1.4)");
  h.global_encoding = read_at<std::uint16_t>(r, hdr::global_encoding, "LAS global encoding");
  h.header_size = read_at<std::uint16_t>(r, hdr::header_size, "LAS header size");
  if (h.header_size < min_header_size(h.minor))
    fail(name, "LAS 1." + std::to_string(h.minor) + " header size " +
                   std::to_string(h.header_size) + " is smaller than the version's minimum of " +
                   std::to_string(min_header_size(h.minor)) + " bytes");
  if (h.header_size > r.size())
    fail(name, "LAS header of " + std::to_string(h.header_size) +
                   " bytes is longer than the file (" + std::to_string(r.size()) +
                   " bytes): truncated");
  h.offset_to_points = r.read<std::uint32_t>("LAS offset to point data");
  h.vlr_count = r.read<std::uint32_t>("LAS number of VLRs");
  h.point_format = r.read<std::uint8_t>("LAS point data record format");
  h.record_length = r.read<std::uint16_t>("LAS point data record length");
  const std::uint32_t legacy_count = r.read<std::uint32_t>("LAS legacy point count");
  r.seek(hdr::scale, "LAS scale factors");
  for (double& s : h.scale) s = r.read<double>("LAS scale factor");
  for (double& o : h.offset) o = r.read<double>("LAS offset");
  if (h.minor >= 3)
    h.waveform_start = read_at<std::uint64_t>(r, hdr::waveform_start, "LAS waveform start");
  h.point_count = legacy_count;
  if (h.minor >= 4) {
    h.first_evlr = read_at<std::uint64_t>(r, hdr::first_evlr, "LAS start of first EVLR");
    h.evlr_count = r.read<std::uint32_t>("LAS number of EVLRs");
    const std::uint64_t count64 = r.read<std::uint64_t>("LAS 64-bit point count");
    if (count64 != 0) {
      if (legacy_count != 0 && legacy_count != count64)
        fail(name, "LAS legacy point count " + std::to_string(legacy_count) +
                       " disagrees with the 64-bit point count " + std::to_string(count64));
      h.point_count = count64;
    }
  }
  if (h.offset_to_points < h.header_size)
    fail(name, "LAS offset to point data (" + std::to_string(h.offset_to_points) +
                   ") lies inside the " + std::to_string(h.header_size) + "-byte header");
  if (h.offset_to_points > r.size())
    fail(name, "LAS offset to point data (" + std::to_string(h.offset_to_points) +
                   ") lies past the end of the file (" + std::to_string(r.size()) +
                   " bytes): truncated");
  if (h.point_format > kMaxPointFormat)
    fail(name, "unknown LAS point data record format " + std::to_string(h.point_format) +
                   " (LAS 1.4 defines 0-10)");
  const std::size_t min_length = point_layout(h.point_format).min_length;
  if (h.record_length < min_length)
    fail(name, "LAS point data record length " + std::to_string(h.record_length) +
                   " is shorter than the " + std::to_string(min_length) + " bytes point format " +
                   std::to_string(h.point_format) + " needs");
  const char axis[3] = {'X', 'Y', 'Z'};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(h.scale[i]) || h.scale[i] == 0.0)
      fail(name, std::string("LAS ") + axis[i] + " scale factor is " + std::to_string(h.scale[i]) +
                     ": must be finite and non-zero");
    if (!std::isfinite(h.offset[i]))
      fail(name, std::string("LAS ") + axis[i] + " offset is not finite");
  }
  return h;
}

}  // namespace adit::io::detail::las
