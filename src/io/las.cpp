// LAS 1.0-1.4 reader (ASPRS LAS 1.4 R15): point data record formats 0-10, scale and
// offset applied in double straight into the cloud, CRS from WKT or GeoTIFF records.
// Every count and offset in the header is checked against the bytes present before
// anything is allocated from it.

#include <cmath>
#include <string>
#include <vector>

#include "byte_reader.hpp"
#include "cloud_builder.hpp"
#include "formats.hpp"
#include "las_crs.hpp"
#include "las_header.hpp"
#include "las_layout.hpp"

namespace adit::io::detail {

namespace {

using namespace las;

void read_vlrs(ByteReader& r, const Header& h, CrsRecords& crs) {
  const std::string& name = r.name();
  const std::size_t room = h.offset_to_points - h.header_size;
  if (h.vlr_count > room / kVlrHeaderSize)
    fail(name, "LAS header states " + std::to_string(h.vlr_count) +
                   " VLRs but there is room for at most " + std::to_string(room / kVlrHeaderSize) +
                   " between the header and the point data");
  r.seek(h.header_size, "LAS VLRs");
  for (std::uint32_t i = 0; i < h.vlr_count; ++i) {
    r.require(kVlrHeaderSize, "a LAS VLR header");
    r.read<std::uint16_t>("VLR reserved");
    const auto user = fixed_string(r.bytes(16, "VLR user id"));
    const auto id = r.read<std::uint16_t>("VLR record id");
    const std::size_t length = r.read<std::uint16_t>("VLR record length");
    r.bytes(32, "VLR description");
    if (r.pos() + length > h.offset_to_points)
      fail(name, "LAS VLR " + std::to_string(i) + " ('" + printable(user) + "' " +
                     std::to_string(id) + ") of " + std::to_string(length) +
                     " bytes runs past the start of the point data at offset " +
                     std::to_string(h.offset_to_points));
    const auto payload = r.bytes(length, "VLR data");
    if (user == kLaszipUser && id == kLaszipRecord) refuse_laz(name, "it has a LASzip VLR");
    if (user == kProjectionUser) crs.add(id, payload, name);
  }
}

void read_evlrs(ByteReader& r, const Header& h, CrsRecords& crs) {
  if (h.evlr_count == 0) return;
  const std::string& name = r.name();
  if (h.first_evlr < h.offset_to_points || h.first_evlr > r.size())
    fail(name, "LAS start of first EVLR (" + std::to_string(h.first_evlr) +
                   ") lies outside the file's point data and end (" + std::to_string(r.size()) +
                   " bytes)");
  const std::size_t room = r.size() - h.first_evlr;
  if (h.evlr_count > room / kEvlrHeaderSize)
    fail(name, "LAS header states " + std::to_string(h.evlr_count) +
                   " EVLRs but the file has room for at most " +
                   std::to_string(room / kEvlrHeaderSize) + ": truncated or corrupt");
  r.seek(h.first_evlr, "LAS EVLRs");
  for (std::uint32_t i = 0; i < h.evlr_count; ++i) {
    r.require(kEvlrHeaderSize, "a LAS EVLR header");
    r.read<std::uint16_t>("EVLR reserved");
    const auto user = fixed_string(r.bytes(16, "EVLR user id"));
    const auto id = r.read<std::uint16_t>("EVLR record id");
    const std::uint64_t length = r.read<std::uint64_t>("EVLR record length");
    r.bytes(32, "EVLR description");
    if (length > r.remaining())
      fail(name, "LAS EVLR " + std::to_string(i) + " ('" + printable(user) + "' " +
                     std::to_string(id) + ") of " + std::to_string(length) +
                     " bytes runs past the end of the file (" + std::to_string(r.remaining()) +
                     " bytes left): truncated");
    const auto payload = r.bytes(static_cast<std::size_t>(length), "EVLR data");
    if (user == kProjectionUser) crs.add(id, payload, name);
  }
}

// The bytes holding point records: from the offset to point data up to the first EVLR
// (or internal waveform data), else the end of the file. The stated count must fill it.
std::span<const std::byte> point_region(const ByteReader& r, const Header& h) {
  const std::string& name = r.name();
  std::size_t end = r.size();
  if (h.evlr_count != 0) {
    if (h.first_evlr < h.offset_to_points || h.first_evlr > r.size())
      fail(name, "LAS start of first EVLR (" + std::to_string(h.first_evlr) +
                     ") lies outside the file's point data and end (" + std::to_string(r.size()) +
                     " bytes)");
    end = static_cast<std::size_t>(h.first_evlr);
  }
  if ((h.global_encoding & kWaveformInternal) && h.waveform_start >= h.offset_to_points &&
      h.waveform_start < end)
    end = static_cast<std::size_t>(h.waveform_start);
  const std::size_t available = end - h.offset_to_points;
  const std::size_t length = h.record_length;
  const std::string stated = "LAS header states " + std::to_string(h.point_count) + " points of " +
                             std::to_string(length) + " bytes";
  if (h.point_count > available / length)
    fail(name, stated + " but only " + std::to_string(available) +
                   " bytes of point data are present (room for " +
                   std::to_string(available / length) +
                   " points): truncated or the count is wrong");
  const std::size_t used = static_cast<std::size_t>(h.point_count) * length;
  if (available - used >= length)
    fail(name, stated + " but " + std::to_string(available) + " bytes of point data follow (" +
                   std::to_string(available / length) + " whole records) and no EVLR explains " +
                   "the rest: the point count is wrong");
  return r.data().subspan(h.offset_to_points, used);
}

std::vector<std::string> field_names(const PointLayout& l, std::size_t record_length) {
  std::vector<std::string> f = {"x", "y", "z", "intensity", "return_number", "number_of_returns"};
  if (l.extended) f.insert(f.end(), {"classification_flags", "scanner_channel"});
  f.insert(f.end(), {"scan_direction_flag", "edge_of_flight_line", "classification"});
  f.push_back(l.extended ? "user_data" : "scan_angle_rank");
  f.push_back(l.extended ? "scan_angle" : "user_data");
  f.push_back("point_source_id");
  if (l.gps_time >= 0) f.push_back("gps_time");
  if (l.rgb >= 0) f.insert(f.end(), {"red", "green", "blue"});
  if (l.nir >= 0) f.push_back("nir");
  if (l.wave >= 0)
    f.insert(f.end(),
             {"wave_packet_descriptor_index", "byte_offset_to_waveform_data",
              "waveform_packet_size", "return_point_waveform_location", "x_t", "y_t", "z_t"});
  if (record_length > l.min_length)
    f.push_back("extra_bytes[" + std::to_string(record_length - l.min_length) + "]");
  return f;
}

}  // namespace

ReadResult read_las(std::span<const std::byte> data, const std::string& name) {
  ByteReader r(data, name);
  const Header h = read_header(r);
  CrsRecords crs;
  read_vlrs(r, h, crs);
  const auto points = point_region(r, h);
  read_evlrs(r, h, crs);

  const PointLayout layout = point_layout(h.point_format);
  CloudBuilder builder(
      {.intensity = true, .time = layout.gps_time >= 0, .ring = false, .classification = true},
      name);
  const auto n = static_cast<std::size_t>(h.point_count);
  builder.reserve(n);
  const std::byte* p = points.data();
  for (std::size_t i = 0; i < n; ++i, p += h.record_length) {
    const double x = ByteReader::load<std::int32_t>(p) * h.scale[0] + h.offset[0];
    const double y = ByteReader::load<std::int32_t>(p + 4) * h.scale[1] + h.offset[1];
    const double z = ByteReader::load<std::int32_t>(p + 8) * h.scale[2] + h.offset[2];
    const float intensity = ByteReader::load<std::uint16_t>(p + kIntensity);
    const double time = layout.gps_time >= 0 ? ByteReader::load<double>(p + layout.gps_time) : 0.0;
    const auto cls = layout.extended
                         ? ByteReader::load<std::uint8_t>(p + kExtendedClassification)
                         : static_cast<std::uint8_t>(
                               ByteReader::load<std::uint8_t>(p + kLegacyClassification) & 0x1F);
    builder.add(x, y, z, intensity, time, 0, cls);
  }

  ReadResult result;
  result.format = Format::las;
  result.encoding = "LAS 1." + std::to_string(h.minor) + " PDRF " + std::to_string(h.point_format);
  result.fields = field_names(layout, h.record_length);
  result.declared_points = h.point_count;
  result.dropped_nonfinite = builder.dropped();
  result.cloud = builder.take();
  result.cloud.crs = crs.combine((h.global_encoding & kWktCrs) != 0);
  return result;
}

}  // namespace adit::io::detail
