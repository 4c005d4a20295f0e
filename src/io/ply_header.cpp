#include "ply_header.hpp"

#include <array>
#include <cmath>
#include <utility>

namespace adit::io::detail {
namespace {

constexpr std::array<std::pair<std::string_view, Scalar>, 16> kTypes{{
    {"char", Scalar::i8},
    {"int8", Scalar::i8},
    {"uchar", Scalar::u8},
    {"uint8", Scalar::u8},
    {"short", Scalar::i16},
    {"int16", Scalar::i16},
    {"ushort", Scalar::u16},
    {"uint16", Scalar::u16},
    {"int", Scalar::i32},
    {"int32", Scalar::i32},
    {"uint", Scalar::u32},
    {"uint32", Scalar::u32},
    {"float", Scalar::f32},
    {"float32", Scalar::f32},
    {"double", Scalar::f64},
    {"float64", Scalar::f64},
}};

class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  PlyHeader parse() {
    PlyHeader h;
    std::vector<std::string_view> words;
    if (!next_line(words) || words.size() != 1 || words[0] != "ply")
      fail(name_, "not a PLY file: the first line is not 'ply'");
    bool have_format = false, ended = false;
    while (!ended) {
      if (!next_line(words))
        fail(name_, "PLY header has no end_header line (file ends after " + std::to_string(line_) +
                        " lines): truncated, or not a PLY file");
      if (words.empty()) continue;
      const std::string_view key = words[0];
      if (key == "end_header") {
        if (words.size() != 1) bad("end_header takes nothing after it");
        ended = true;
      } else if (key == "format") {
        if (have_format) bad("duplicate format line");
        if (words.size() != 3 || (words[2] != "1.0" && words[2] != "1"))
          bad("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
        if (words[1] == "ascii")
          h.format = PlyFormat::ascii;
        else if (words[1] == "binary_little_endian")
          h.format = PlyFormat::binary_little_endian;
        else if (words[1] == "binary_big_endian")
          h.format = PlyFormat::binary_big_endian;
        else
          bad("unknown format '" + printable(words[1]) + "'");
        have_format = true;
      } else if (key == "comment") {
        if (words.size() >= 2 && words[1] == "adit_origin") origin(words, h);
      } else if (key == "obj_info") {
        continue;
      } else if (key == "element") {
        if (words.size() != 3) bad("expected 'element NAME COUNT'");
        const auto count = parse_count(words[2]);
        if (!count)
          bad("element '" + printable(words[1]) + "' count '" + printable(words[2]) +
              "' is not a non-negative integer");
        h.elements.push_back({std::string(words[1]), *count, {}});
      } else if (key == "property") {
        property(words, h);
      } else {
        bad("unknown keyword '" + printable(key) +
            "' (expected format, comment, obj_info, element, property or end_header)");
      }
    }
    if (!have_format) fail(name_, "PLY header has no format line");
    h.data_offset = pos_;
    h.data_line = line_;
    return h;
  }

 private:
  [[noreturn]] void bad(const std::string& what) const {
    fail(name_, "PLY header line " + std::to_string(line_) + ": " + what);
  }

  // The next line's words; false at the end of the text. CR before LF is dropped.
  bool next_line(std::vector<std::string_view>& words) {
    if (pos_ >= text_.size()) return false;
    const std::size_t nl = text_.find('\n', pos_);
    if (nl == std::string_view::npos) return false;  // a header line always ends
    split_words(trim_right(text_.substr(pos_, nl - pos_)), words);
    pos_ = nl + 1;
    ++line_;
    return true;
  }

  Scalar type(std::string_view word) const {
    const auto t = ply_type(word);
    if (!t)
      bad("unknown property type '" + printable(word) +
          "' (expected char, uchar, short, ushort, int, uint, float, double or their "
          "int8..float64 names)");
    return *t;
  }

  void property(const std::vector<std::string_view>& w, PlyHeader& h) const {
    if (h.elements.empty()) bad("property before any element");
    PlyProperty p;
    if (w.size() >= 2 && w[1] == "list") {
      if (w.size() != 5) bad("expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
      p.list_count = type(w[2]);
      if (!is_integer(*p.list_count))
        bad("list count type '" + printable(w[2]) + "' is not an integer type");
      p.type = type(w[3]);
      p.name = std::string(w[4]);
    } else {
      if (w.size() != 3) bad("expected 'property TYPE NAME'");
      p.type = type(w[1]);
      p.name = std::string(w[2]);
    }
    h.elements.back().properties.push_back(std::move(p));
  }

  void origin(const std::vector<std::string_view>& w, PlyHeader& h) const {
    if (w.size() != 5) bad("'comment adit_origin' takes three numbers");
    for (int a = 0; a < 3; ++a) {
      const auto v = parse_number(w[2 + a]);
      if (!v || !std::isfinite(*v))
        bad("adit_origin value '" + printable(w[2 + a]) + "' is not a finite number");
      h.origin[a] = *v;
    }
  }

  std::string_view text_;
  const std::string& name_;
  std::size_t pos_ = 0, line_ = 0;
};

}  // namespace

std::optional<Scalar> ply_type(std::string_view word) {
  for (const auto& [n, t] : kTypes)
    if (n == word) return t;
  return std::nullopt;
}

std::string_view ply_type_name(Scalar t) {
  switch (t) {
    case Scalar::i8:
      return "char";
    case Scalar::u8:
      return "uchar";
    case Scalar::i16:
      return "short";
    case Scalar::u16:
      return "ushort";
    case Scalar::i32:
      return "int";
    case Scalar::u32:
      return "uint";
    case Scalar::f32:
      return "float";
    case Scalar::f64:
      return "double";
    case Scalar::i64:
    case Scalar::u64:
      break;  // not PLY types
  }
  return "double";
}

std::string_view ply_format_name(PlyFormat f) {
  switch (f) {
    case PlyFormat::ascii:
      return "ascii 1.0";
    case PlyFormat::binary_little_endian:
      return "binary_little_endian 1.0";
    case PlyFormat::binary_big_endian:
      return "binary_big_endian 1.0";
  }
  return "unknown";
}

PlyHeader parse_ply_header(std::string_view text, const std::string& name) {
  return HeaderParser(text, name).parse();
}

}  // namespace adit::io::detail
