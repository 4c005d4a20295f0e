#include "pcd_header.hpp"

#include <array>

namespace adit::io::detail {
namespace {

std::optional<Scalar> pcd_type(std::string_view type, std::uint64_t size) {
  if (type == "F") {
    if (size == 4) return Scalar::f32;
    if (size == 8) return Scalar::f64;
  } else if (type == "I" || type == "U") {
    const bool s = type == "I";
    if (size == 1) return s ? Scalar::i8 : Scalar::u8;
    if (size == 2) return s ? Scalar::i16 : Scalar::u16;
    if (size == 4) return s ? Scalar::i32 : Scalar::u32;
    if (size == 8) return s ? Scalar::i64 : Scalar::u64;
  }
  return std::nullopt;
}

// The header lines seen so far, by keyword; each may appear once.
struct Lines {
  std::optional<std::vector<std::string_view>> fields, size, type, count, viewpoint;
  std::optional<std::uint64_t> width, height, points;
  std::optional<PcdData> data;
};

class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  PcdHeader parse() {
    PcdHeader h;
    std::size_t pos = 0;
    std::vector<std::string_view> words;
    while (!seen_.data) {
      if (pos >= text_.size())
        fail(name_, "PCD header has no DATA line (file ends after " + std::to_string(line_) +
                        " lines): truncated, or not a PCD file");
      const std::size_t nl = text_.find('\n', pos);
      const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
      const std::string_view line = trim_right(text_.substr(pos, end - pos));
      pos = nl == std::string_view::npos ? text_.size() : nl + 1;
      ++line_;
      split_words(line, words);
      if (words.empty() || words[0].front() == '#') continue;
      keyword(words);
    }
    h.data = *seen_.data;
    h.data_offset = pos;
    h.data_line = line_;
    build(h);
    return h;
  }

 private:
  [[noreturn]] void bad(const std::string& what) const {
    fail(name_, "PCD header line " + std::to_string(line_) + ": " + what);
  }

  template <class T>
  void once(std::optional<T>& slot, const T& value, std::string_view key) {
    if (slot) bad("duplicate " + std::string(key) + " line");
    slot = value;
  }

  std::uint64_t one_count(const std::vector<std::string_view>& w) const {
    if (w.size() != 2)
      bad(std::string(w[0]) + " takes one number, got " + std::to_string(w.size() - 1));
    const auto v = parse_count(w[1]);
    if (!v) bad(std::string(w[0]) + " '" + printable(w[1]) + "' is not a non-negative integer");
    return *v;
  }

  void keyword(const std::vector<std::string_view>& w) {
    const std::string_view key = w[0];
    const std::vector<std::string_view> rest(w.begin() + 1, w.end());
    if (key == "VERSION") {
      if (rest.size() != 1) bad("VERSION takes one value");
    } else if (key == "FIELDS" || key == "COLUMNS") {
      if (rest.empty()) bad("FIELDS lists no fields");
      once(seen_.fields, rest, key);
    } else if (key == "SIZE") {
      once(seen_.size, rest, key);
    } else if (key == "TYPE") {
      once(seen_.type, rest, key);
    } else if (key == "COUNT") {
      once(seen_.count, rest, key);
    } else if (key == "VIEWPOINT") {
      if (rest.size() != 7) bad("VIEWPOINT takes 7 numbers (tx ty tz qw qx qy qz)");
      for (auto v : rest)
        if (!parse_number(v)) bad("VIEWPOINT value '" + printable(v) + "' is not a number");
      once(seen_.viewpoint, rest, key);
    } else if (key == "WIDTH") {
      once(seen_.width, one_count(w), key);
    } else if (key == "HEIGHT") {
      once(seen_.height, one_count(w), key);
    } else if (key == "POINTS") {
      once(seen_.points, one_count(w), key);
    } else if (key == "DATA") {
      if (rest.size() != 1) bad("DATA takes one value (ascii, binary or binary_compressed)");
      if (rest[0] == "ascii")
        seen_.data = PcdData::ascii;
      else if (rest[0] == "binary")
        seen_.data = PcdData::binary;
      else if (rest[0] == "binary_compressed")
        seen_.data = PcdData::binary_compressed;
      else
        bad("unknown DATA encoding '" + printable(rest[0]) +
            "' (expected ascii, binary or binary_compressed)");
    } else {
      bad("unknown keyword '" + printable(key) +
          "' (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or "
          "DATA)");
    }
  }

  void build(PcdHeader& h) const {
    if (!seen_.fields) fail(name_, "PCD header has no FIELDS line");
    if (!seen_.size) fail(name_, "PCD header has no SIZE line");
    if (!seen_.type) fail(name_, "PCD header has no TYPE line");
    const auto& names = *seen_.fields;
    const auto n = names.size();
    const auto check_len = [&](const std::vector<std::string_view>& v, const char* key) {
      if (v.size() != n)
        fail(name_, std::string("PCD header: ") + key + " has " + std::to_string(v.size()) +
                        " entries but FIELDS has " + std::to_string(n));
    };
    check_len(*seen_.size, "SIZE");
    check_len(*seen_.type, "TYPE");
    if (seen_.count) check_len(*seen_.count, "COUNT");

    std::uint64_t offset = 0, values = 0;
    for (std::size_t i = 0; i < n; ++i) {
      PcdField f;
      f.name = std::string(names[i]);
      const auto size = parse_count((*seen_.size)[i]);
      const auto type = size ? pcd_type((*seen_.type)[i], *size) : std::nullopt;
      if (!type)
        fail(name_, "PCD field '" + printable(f.name) + "' has TYPE " +
                        printable((*seen_.type)[i]) + " SIZE " + printable((*seen_.size)[i]) +
                        ": not a known type (I and U take SIZE 1, 2, 4 or 8; F takes 4 or 8)");
      f.type = *type;
      if (seen_.count) {
        const auto c = parse_count((*seen_.count)[i]);
        if (!c || *c == 0 || *c > (1u << 24))
          fail(name_, "PCD field '" + printable(f.name) + "' has COUNT '" +
                          printable((*seen_.count)[i]) + "' (expected 1 to 16777216)");
        f.count = *c;
      }
      f.offset = offset;
      offset += f.bytes();  // bounded: at most n * 8 * 2^24, n < text size
      values += f.count;
      if (f.name != "_") {
        const auto slot = slot_for_name(f.name);
        const bool taken = std::any_of(h.fields.begin(), h.fields.end(),
                                       [&](const PcdField& g) { return g.slot == slot; });
        if (slot && !taken && f.count == 1) f.slot = slot;
        if (slot && *slot <= Slot::z && f.count != 1)
          fail(name_, "PCD field '" + f.name + "' has COUNT " + std::to_string(f.count) +
                          "; coordinates must have COUNT 1");
        // Integer `t` is nanoseconds (Ouster's convention); floating time is seconds.
        if (f.slot == Slot::time && is_integer(f.type) && iequals(f.name, "t")) f.scale = 1e-9;
      }
      h.fields.push_back(std::move(f));
    }
    h.record_size = offset;
    h.values_per_point = values;
    for (const Slot s : {Slot::x, Slot::y, Slot::z}) {
      if (std::none_of(h.fields.begin(), h.fields.end(),
                       [&](const PcdField& f) { return f.slot == s; })) {
        std::string list;
        for (auto v : names) list += " " + printable(v);
        fail(name_, std::string("PCD file has no '") + "xyz"[static_cast<int>(s)] +
                        "' field (FIELDS" + list + "): x, y and z are required");
      }
    }

    h.height = seen_.height.value_or(1);
    if (seen_.width) {
      h.width = *seen_.width;
      const auto wh = checked_mul(h.width, h.height);
      if (seen_.points && (!wh || *wh != *seen_.points))
        fail(name_, "PCD header: POINTS " + std::to_string(*seen_.points) +
                        " disagrees with WIDTH " + std::to_string(h.width) + " x HEIGHT " +
                        std::to_string(h.height) +
                        (wh ? " = " + std::to_string(*wh) : std::string(" (overflows)")));
      if (!wh) fail(name_, "PCD header: WIDTH x HEIGHT overflows");
      h.points = *wh;
    } else if (seen_.points) {
      h.points = *seen_.points;
      h.width = h.points;
      h.height = 1;
    } else {
      fail(name_, "PCD header has neither WIDTH nor POINTS");
    }
  }

  std::string_view text_;
  const std::string& name_;
  std::size_t line_ = 0;
  Lines seen_;
};

}  // namespace

std::string_view pcd_data_name(PcdData d) {
  switch (d) {
    case PcdData::ascii:
      return "ascii";
    case PcdData::binary:
      return "binary";
    case PcdData::binary_compressed:
      return "binary_compressed";
  }
  return "unknown";
}

PcdHeader parse_pcd_header(std::string_view text, const std::string& name) {
  return HeaderParser(text, name).parse();
}

}  // namespace adit::io::detail
