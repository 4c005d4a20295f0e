// PCD reader: ascii, binary and binary_compressed (LZF, field-major) data.
//
// Counts are checked against the bytes actually present before anything is
// allocated. A valid header with 0 points gives an empty cloud (declared_points 0);
// consumers that need points refuse it. Binary data may end in up to 4096 bytes of
// zero padding (PCL's writer pads files to a page); any other byte beyond the stated
// points is refused, as is ascii data without a final line end (a truncated last line).
// VIEWPOINT is validated but not applied (as PCL's readers do by default).

#include <lzf.h>

#include <algorithm>
#include <vector>

#include "byte_reader.hpp"
#include "formats.hpp"
#include "pcd_header.hpp"

namespace adit::io::detail {
namespace {

// LZF's largest expansion: a 3-byte back reference yields at most 264 bytes.
constexpr std::uint64_t kLzfMaxExpansion = 88;
// Zero padding tolerated after the data (PCL pads its files to a 4096-byte page).
constexpr std::size_t kMaxPadding = 4096;

std::string plural(std::uint64_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

// Where each slot's value of point i lives: base + offset + i * stride.
struct Column {
  std::uint64_t offset = 0, stride = 0;
  Scalar type = Scalar::f32;
  double scale = 1.0;
};

struct Plan {
  std::array<std::optional<Column>, kSlotCount> columns;
  std::array<bool, kSlotCount> filled{};
};

Plan plan_for(const PcdHeader& h, bool field_major) {
  Plan p;
  std::uint64_t block = 0;  // start of a field's block in field-major data
  for (const PcdField& f : h.fields) {
    if (f.slot) {
      const auto s = static_cast<std::size_t>(*f.slot);
      p.columns[s] = field_major ? Column{block, f.bytes(), f.type, f.scale}
                                 : Column{f.offset, h.record_size, f.type, f.scale};
      p.filled[s] = true;
    }
    block += h.points * f.bytes();  // callers checked points * record_size fits
  }
  return p;
}

void read_columns(const std::byte* base, const PcdHeader& h, const Plan& plan,
                  CloudBuilder& builder) {
  builder.reserve(h.points);
  SlotValues v{};
  for (std::uint64_t i = 0; i < h.points; ++i) {
    for (std::size_t s = 0; s < kSlotCount; ++s) {
      const auto& c = plan.columns[s];
      if (c) v[s] = load_scalar(base + c->offset + i * c->stride, c->type) * c->scale;
    }
    add_point(builder, v);
  }
}

// PCL's writer pads its files with zeros to a whole page (header included); anything
// else after the stated points means the counts lie or the file is corrupt.
void check_padding(std::span<const std::byte> tail, const std::string& name,
                   const std::string& where) {
  const auto nonzero =
      std::find_if(tail.begin(), tail.end(), [](std::byte b) { return b != std::byte{0}; });
  if (tail.size() > kMaxPadding || nonzero != tail.end())
    fail(name, "PCD " + plural(tail.size(), "byte") + " of data " + where +
                   (nonzero != tail.end() ? "" : ", more than a page of zero padding") +
                   ": POINTS understates the data, or the file is corrupt");
}

std::uint64_t expected_bytes(const PcdHeader& h, const std::string& name, std::uint64_t have) {
  const auto need = checked_mul(h.points, h.record_size);
  if (!need)
    fail(name, "PCD POINTS " + std::to_string(h.points) + " x " + std::to_string(h.record_size) +
                   "-byte records overflows; the file has " + std::to_string(have) + " data bytes");
  return *need;
}

void read_binary(std::span<const std::byte> body, const PcdHeader& h, const std::string& name,
                 CloudBuilder& builder) {
  const std::uint64_t need = expected_bytes(h, name, body.size());
  const std::string what = "POINTS " + std::to_string(h.points) + " x " +
                           std::to_string(h.record_size) + "-byte records need " +
                           std::to_string(need) + " bytes after the header";
  if (body.size() < need)
    fail(name, "PCD binary data is short: " + what + ", the file has " +
                   std::to_string(body.size()) + " (" + plural(need - body.size(), "byte") +
                   " missing): truncated, or POINTS overstates the data");
  check_padding(body.subspan(need), name, "beyond the stated points (" + what + ")");
  read_columns(body.data(), h, plan_for(h, false), builder);
}

void read_compressed(std::span<const std::byte> body, const PcdHeader& h, const std::string& name,
                     CloudBuilder& builder) {
  ByteReader in(body, name);
  const auto compressed = in.read<std::uint32_t>("the binary_compressed size header");
  const auto uncompressed = in.read<std::uint32_t>("the binary_compressed size header");
  if (compressed > in.remaining())
    fail(name, "PCD binary_compressed block claims " + std::to_string(compressed) +
                   " bytes but only " + std::to_string(in.remaining()) + " follow (" +
                   plural(compressed - in.remaining(), "byte") + " missing): truncated");
  const auto block = in.bytes(compressed, "the LZF block");
  check_padding(in.bytes(in.remaining(), "the padding"), name, "after the LZF block");
  if (uncompressed > std::uint64_t{compressed} * kLzfMaxExpansion)
    fail(name, "PCD binary_compressed uncompressed size " + std::to_string(uncompressed) +
                   " cannot come from a " + std::to_string(compressed) +
                   "-byte LZF block (LZF expands at most 88 times): corrupt header");
  const std::uint64_t need = expected_bytes(h, name, uncompressed);
  if (uncompressed != need)
    fail(name, "PCD binary_compressed uncompressed size " + std::to_string(uncompressed) +
                   " disagrees with POINTS " + std::to_string(h.points) + " x " +
                   std::to_string(h.record_size) + "-byte records = " + std::to_string(need));
  std::vector<std::byte> raw(uncompressed);
  if (uncompressed > 0) {
    const unsigned n = lzf_decompress(block.data(), compressed, raw.data(), uncompressed);
    if (n != uncompressed)
      fail(name, "PCD binary_compressed LZF block is corrupt (decompressed " + std::to_string(n) +
                     " of " + std::to_string(uncompressed) + " bytes)");
  }
  read_columns(raw.data(), h, plan_for(h, true), builder);
}

void read_ascii(std::string_view text, const PcdHeader& h, const std::string& name,
                CloudBuilder& builder) {
  // A point needs at least a character and a line end, so the text bounds the count
  // (checked before reserving; the lines themselves are checked one by one).
  const std::uint64_t n = h.values_per_point;
  if (h.points > text.size() / 2)
    fail(name, "PCD POINTS " + std::to_string(h.points) + " cannot fit in the " +
                   std::to_string(text.size()) +
                   " bytes of ascii data: POINTS overstates the data, or the file is truncated");
  if (h.points > 0 && 2 * n - 1 > text.size())
    fail(name, "PCD fields hold " + std::to_string(n) + " values per point, more than the " +
                   std::to_string(text.size()) + " bytes of ascii data can hold");
  builder.reserve(std::min<std::uint64_t>(h.points, text.size() / (2 * n) + 1));
  // Column of each slot's value on a line.
  std::array<std::optional<std::size_t>, kSlotCount> column;
  std::array<double, kSlotCount> scale{};
  std::size_t col = 0;
  for (const PcdField& f : h.fields) {
    if (f.slot) {
      column[static_cast<std::size_t>(*f.slot)] = col;
      scale[static_cast<std::size_t>(*f.slot)] = f.scale;
    }
    col += f.count;
  }
  std::vector<std::string_view> words;
  std::vector<double> values;  // sized from a line's actual words, never from COUNT alone
  std::uint64_t read = 0;
  std::size_t line_no = h.data_line, pos = 0;
  SlotValues v{};
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    split_words(trim_right(text.substr(pos, end - pos)), words);
    pos = end + 1;
    ++line_no;
    if (words.empty()) continue;
    const std::string where = "PCD ascii data, line " + std::to_string(line_no) + ": ";
    if (read == h.points)
      fail(name, where + "data beyond the POINTS " + std::to_string(h.points) +
                     " points the header states");
    if (nl == std::string_view::npos)
      fail(name, where + "the last line has no line end: the file is truncated");
    if (words.size() != n)
      fail(name, where + std::to_string(words.size()) + " values, expected " + std::to_string(n) +
                     (words.size() < n ? " (too few)" : " (too many)"));
    values.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const auto x = parse_number(words[k]);
      if (!x) fail(name, where + "'" + printable(words[k]) + "' is not a number");
      values[k] = *x;
    }
    for (std::size_t s = 0; s < kSlotCount; ++s)
      if (column[s]) v[s] = values[*column[s]] * scale[s];
    add_point(builder, v);
    ++read;
  }
  if (read < h.points)
    fail(name, "PCD ascii data ends after " + std::to_string(read) + " of POINTS " +
                   std::to_string(h.points) + " points (line " + std::to_string(line_no) +
                   "): truncated, or POINTS overstates the data");
}

}  // namespace

ReadResult read_pcd(std::span<const std::byte> data, const std::string& name) {
  const PcdHeader h = parse_pcd_header(as_chars(data), name);
  std::array<bool, kSlotCount> filled{};
  for (const PcdField& f : h.fields)
    if (f.slot) filled[static_cast<std::size_t>(*f.slot)] = true;
  CloudBuilder builder(attributes_of(filled), name);
  const auto body = data.subspan(h.data_offset);
  switch (h.data) {
    case PcdData::ascii:
      read_ascii(as_chars(body), h, name, builder);
      break;
    case PcdData::binary:
      read_binary(body, h, name, builder);
      break;
    case PcdData::binary_compressed:
      read_compressed(body, h, name, builder);
      break;
  }
  ReadResult r;
  r.format = Format::pcd;
  r.encoding = std::string(pcd_data_name(h.data));
  for (const PcdField& f : h.fields) r.fields.push_back(f.name);
  r.declared_points = h.points;
  r.dropped_nonfinite = builder.dropped();
  r.cloud = builder.take();
  return r;
}

}  // namespace adit::io::detail
