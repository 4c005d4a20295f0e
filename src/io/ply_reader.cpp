// PLY reader: ascii and binary (either byte order). The vertex element's x, y, z and
// mapped attributes (see point_slots.hpp) fill the cloud; every other property and
// element is skipped, list properties included. Counts are checked against the bytes
// present before anything is allocated; bytes or lines beyond the last element are
// refused, as is ascii data without a final line end (a truncated last line). A valid
// header with 0 vertices gives an empty cloud (declared_points 0).

#include <vector>

#include "byte_reader.hpp"
#include "formats.hpp"
#include "ply_header.hpp"
#include "point_slots.hpp"

namespace adit::io::detail {
namespace {

// For the vertex element: which slot each property fills (nullopt: skipped).
using SlotOf = std::vector<std::optional<Slot>>;

std::string count_of(const PlyElement& e) {
  return std::to_string(e.count) + " '" + printable(e.name) + "' item" + (e.count == 1 ? "" : "s");
}

class BodyReader {
 public:
  BodyReader(std::span<const std::byte> data, const PlyHeader& h, const std::string& name)
      : data_(data), h_(h), name_(name) {}

  void read(const PlyElement* vertex, const SlotOf& slots, CloudBuilder& builder) {
    if (h_.format == PlyFormat::ascii) {
      ascii(vertex, slots, builder);
    } else {
      binary(vertex, slots, builder);
    }
  }

 private:
  void binary(const PlyElement* vertex, const SlotOf& slots, CloudBuilder& builder) {
    const bool big = h_.format == PlyFormat::binary_big_endian;
    ByteReader in(data_.subspan(h_.data_offset), name_);
    for (const PlyElement& e : h_.elements) {
      const bool is_vertex = &e == vertex;
      if (e.properties.empty()) continue;
      if (!e.has_lists()) {
        const auto need = checked_mul(e.count, e.scalar_bytes());
        if (!need || *need > in.remaining())
          fail(name_, "PLY binary data is short: " + count_of(e) + " x " +
                          std::to_string(e.scalar_bytes()) + " bytes need " +
                          (need ? std::to_string(*need) : std::string("more than 2^64")) +
                          " bytes at offset " + std::to_string(h_.data_offset + in.pos()) +
                          ", the file has " + std::to_string(in.remaining()) +
                          (need ? " (" + std::to_string(*need - in.remaining()) + " missing)"
                                : std::string()) +
                          ": truncated, or the element count overstates the data");
        if (!is_vertex) {
          in.seek(in.pos() + *need, "the next element");
          continue;
        }
      }
      if (is_vertex) builder.reserve(std::min<std::uint64_t>(e.count, in.remaining()));
      SlotValues v{};
      for (std::uint64_t i = 0; i < e.count; ++i) {
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          const PlyProperty& p = e.properties[k];
          if (p.list_count) {
            skip_list(in, p, e, i, big);
            continue;
          }
          const auto s = in.bytes(scalar_size(p.type), "a PLY property");
          if (is_vertex && slots[k])
            v[static_cast<std::size_t>(*slots[k])] = load_scalar(s.data(), p.type, big);
        }
        if (is_vertex) add_point(builder, v, h_.origin);
      }
    }
    if (in.remaining() > 0)
      fail(name_, "PLY binary data has " + std::to_string(in.remaining()) +
                      " bytes beyond the last element: an element count understates the data, "
                      "or the file is corrupt");
  }

  void skip_list(ByteReader& in, const PlyProperty& p, const PlyElement& e, std::uint64_t i,
                 bool big) {
    const auto c = in.bytes(scalar_size(*p.list_count), "a PLY list count");
    const double n = load_scalar(c.data(), *p.list_count, big);
    const std::uint64_t item = scalar_size(p.type);
    if (n < 0 || n * static_cast<double>(item) > static_cast<double>(in.remaining()))
      fail(name_, "PLY list '" + printable(p.name) + "' of '" + printable(e.name) + "' item " +
                      std::to_string(i) + " claims " + std::to_string(static_cast<long long>(n)) +
                      " entries of " + std::to_string(item) + " bytes, but only " +
                      std::to_string(in.remaining()) + " bytes remain: truncated or corrupt");
    in.seek(in.pos() + static_cast<std::size_t>(n) * item, "the end of a PLY list");
  }

  // The words of the next non-blank line; false at the end of the data.
  bool next_line(std::vector<std::string_view>& words) {
    while (pos_ < text_.size()) {
      const std::size_t nl = text_.find('\n', pos_);
      const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
      split_words(trim_right(text_.substr(pos_, end - pos_)), words);
      pos_ = end + 1;
      ++line_;
      if (words.empty()) continue;
      if (nl == std::string_view::npos)
        fail(name_, where() + "the last line has no line end: the file is truncated");
      return true;
    }
    return false;
  }

  std::string where() const { return "PLY ascii data, line " + std::to_string(line_) + ": "; }

  double number(const std::vector<std::string_view>& w, std::size_t& k, const PlyProperty& p) {
    if (k >= w.size())
      fail(name_, where() + "too few values (" + std::to_string(w.size()) + "; property '" +
                      printable(p.name) + "' is missing)");
    const auto v = parse_number(w[k]);
    if (!v) fail(name_, where() + "'" + printable(w[k]) + "' is not a number");
    ++k;
    return *v;
  }

  void ascii(const PlyElement* vertex, const SlotOf& slots, CloudBuilder& builder) {
    text_ = as_chars(data_.subspan(h_.data_offset));
    line_ = h_.data_line;
    std::vector<std::string_view> w;
    for (const PlyElement& e : h_.elements) {
      const bool is_vertex = &e == vertex;
      if (e.properties.empty()) continue;
      if (is_vertex)  // a vertex line holds at least one character per property plus a separator
        builder.reserve(std::min<std::uint64_t>(e.count, text_.size() / (2 * e.properties.size())));
      SlotValues v{};
      for (std::uint64_t i = 0; i < e.count; ++i) {
        if (!next_line(w))
          fail(name_, "PLY ascii data ends after " + std::to_string(i) + " of " + count_of(e) +
                          " (line " + std::to_string(line_) +
                          "): truncated, or the element count overstates the data");
        std::size_t k = 0;
        for (std::size_t j = 0; j < e.properties.size(); ++j) {
          const PlyProperty& p = e.properties[j];
          if (p.list_count) {
            if (k >= w.size()) number(w, k, p);  // throws: too few values
            const auto n = parse_count(w[k]);
            if (!n || *n > w.size() - k - 1)
              fail(name_, where() + "list '" + printable(p.name) + "' count '" + printable(w[k]) +
                              "' is not a count of the values that follow");
            for (std::uint64_t m = 0; m <= *n; ++m) number(w, k, p);  // validates the entries
            continue;
          }
          const double x = number(w, k, p);
          if (is_vertex && slots[j]) v[static_cast<std::size_t>(*slots[j])] = x;
        }
        if (k != w.size())
          fail(name_, where() + std::to_string(w.size()) + " values, expected " +
                          std::to_string(k) + " for a '" + printable(e.name) + "' item (too many)");
        if (is_vertex) add_point(builder, v, h_.origin);
      }
    }
    if (next_line(w))
      fail(name_, where() +
                      "data beyond the last element: an element count understates the "
                      "data, or the file is corrupt");
  }

  std::span<const std::byte> data_;
  const PlyHeader& h_;
  const std::string& name_;
  std::string_view text_;
  std::size_t pos_ = 0, line_ = 0;
};

}  // namespace

ReadResult read_ply(std::span<const std::byte> data, const std::string& name) {
  const PlyHeader h = parse_ply_header(as_chars(data), name);
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : h.elements)
    if (e.name == "vertex" && !vertex) vertex = &e;
  if (!vertex) fail(name, "PLY file has no 'vertex' element");

  SlotOf slots;
  std::array<bool, kSlotCount> filled{};
  for (const PlyProperty& p : vertex->properties) {
    auto s = slot_for_name(p.name);
    if (s && filled[static_cast<std::size_t>(*s)]) s.reset();  // the first one wins
    if (s && p.list_count) {
      if (*s <= Slot::z)
        fail(name, "PLY vertex property '" + p.name + "' is a list; coordinates must be scalars");
      s.reset();
    }
    if (s) filled[static_cast<std::size_t>(*s)] = true;
    slots.push_back(s);
  }
  for (const Slot s : {Slot::x, Slot::y, Slot::z})
    if (!filled[static_cast<std::size_t>(s)])
      fail(name, std::string("PLY vertex element has no '") + "xyz"[static_cast<int>(s)] +
                     "' property: x, y and z are required");

  CloudBuilder builder(attributes_of(filled), name);
  BodyReader(data, h, name).read(vertex, slots, builder);

  ReadResult r;
  r.format = Format::ply;
  r.encoding = std::string(ply_format_name(h.format));
  for (const PlyElement& e : h.elements)
    for (const PlyProperty& p : e.properties)
      r.fields.push_back(&e == vertex ? p.name : e.name + "." + p.name);
  r.declared_points = vertex->count;
  r.dropped_nonfinite = builder.dropped();
  r.cloud = builder.take();
  return r;
}

}  // namespace adit::io::detail
