#include "multipart.hpp"

#include <algorithm>
#include <functional>

namespace adit::server {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Splits "a; k=v; k2=\"v 2\"" into the leading value and its parameters (names lower-cased).
struct HeaderValue {
  std::string value;
  std::vector<std::pair<std::string, std::string>> params;
  const std::string* param(std::string_view key) const {
    for (const auto& [k, v] : params) {
      if (k == key) return &v;
    }
    return nullptr;
  }
};

HeaderValue split_params(std::string_view text, std::string_view what) {
  HeaderValue hv;
  std::size_t i = text.find(';');
  hv.value = lower(trim(text.substr(0, i)));
  while (i != std::string_view::npos && i < text.size()) {
    ++i;  // past ';'
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (i >= text.size()) break;
    const std::size_t eq = text.find('=', i);
    if (eq == std::string_view::npos) {
      throw MultipartError(std::string(what) + ": parameter without '=' in '" + std::string(text) +
                           "'");
    }
    const std::string key = lower(trim(text.substr(i, eq - i)));
    std::string value;
    std::size_t j = eq + 1;
    if (j < text.size() && text[j] == '"') {
      ++j;
      while (j < text.size() && text[j] != '"') {
        if (text[j] == '\\' && j + 1 < text.size()) ++j;
        value.push_back(text[j++]);
      }
      if (j >= text.size()) {
        throw MultipartError(std::string(what) + ": unterminated quoted string in '" +
                             std::string(text) + "'");
      }
      ++j;
      while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
      if (j < text.size() && text[j] != ';') {
        throw MultipartError(std::string(what) + ": text after a quoted value in '" +
                             std::string(text) + "'");
      }
      i = j;
    } else {
      const std::size_t end = text.find(';', j);
      value = std::string(trim(text.substr(j, end == std::string_view::npos ? end : end - j)));
      i = end;
    }
    hv.params.emplace_back(key, value);
  }
  return hv;
}

bool boundary_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         std::string_view("'()+_,-./:=? ").find(c) != std::string_view::npos;
}

std::size_t find(std::string_view hay, std::string_view needle, std::size_t from) {
  if (from > hay.size()) return std::string_view::npos;
  const auto it = std::search(hay.begin() + static_cast<std::ptrdiff_t>(from), hay.end(),
                              std::boyer_moore_horspool_searcher(needle.begin(), needle.end()));
  return it == hay.end() ? std::string_view::npos : static_cast<std::size_t>(it - hay.begin());
}

MultipartPart parse_part_headers(std::string_view headers, std::size_t index) {
  MultipartPart part;
  bool have_disposition = false;
  const std::string where = "multipart part " + std::to_string(index + 1);
  while (!headers.empty()) {
    const auto eol = headers.find("\r\n");
    const std::string_view line = headers.substr(0, eol);
    headers.remove_prefix(eol == std::string_view::npos ? headers.size() : eol + 2);
    const auto colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0) {
      throw MultipartError(where + ": malformed header line '" + std::string(line) + "'");
    }
    const std::string name = lower(trim(line.substr(0, colon)));
    const std::string_view value = trim(line.substr(colon + 1));
    if (name == "content-disposition") {
      if (have_disposition) throw MultipartError(where + ": two Content-Disposition headers");
      have_disposition = true;
      const HeaderValue hv = split_params(value, where + " Content-Disposition");
      if (hv.value != "form-data") {
        throw MultipartError(where + ": Content-Disposition must be form-data, not '" + hv.value +
                             "'");
      }
      const std::string* n = hv.param("name");
      if (n == nullptr || n->empty()) {
        throw MultipartError(where + ": Content-Disposition has no name");
      }
      part.name = *n;
      if (const std::string* f = hv.param("filename")) part.filename = *f;
    } else if (name == "content-type") {
      part.content_type = lower(value);
    }  // other part headers (Content-Transfer-Encoding is deprecated by RFC 7578) are ignored
  }
  if (!have_disposition) throw MultipartError(where + ": no Content-Disposition header");
  return part;
}

}  // namespace

std::string multipart_boundary(std::string_view content_type) {
  const HeaderValue hv = split_params(content_type, "Content-Type");
  if (hv.value != "multipart/form-data") {
    throw MultipartError("Content-Type '" + hv.value + "' is not multipart/form-data");
  }
  const std::string* b = hv.param("boundary");
  if (b == nullptr || b->empty()) {
    throw MultipartError("Content-Type multipart/form-data has no boundary parameter");
  }
  if (b->size() > 70) throw MultipartError("multipart boundary is longer than 70 characters");
  if (!std::all_of(b->begin(), b->end(), boundary_char) || b->back() == ' ') {
    throw MultipartError("multipart boundary '" + *b + "' holds characters RFC 2046 forbids");
  }
  return *b;
}

std::vector<MultipartPart> parse_multipart(std::string_view body, std::string_view boundary,
                                           const MultipartLimits& limits) {
  const std::string dash = "--" + std::string(boundary);
  const std::string delimiter = "\r\n" + dash;
  std::size_t pos;
  if (body.substr(0, dash.size()) == dash) {
    pos = dash.size();
  } else {
    const std::size_t first = find(body, delimiter, 0);
    if (first == std::string_view::npos) {
      throw MultipartError("multipart body does not contain the boundary '" +
                           std::string(boundary) + "'");
    }
    pos = first + delimiter.size();
  }
  std::vector<MultipartPart> parts;
  for (;;) {
    // After a delimiter: "--" closes the body, CRLF starts a part (transport padding allowed).
    while (pos < body.size() && (body[pos] == ' ' || body[pos] == '\t')) ++pos;
    if (body.substr(pos, 2) == "--") {
      if (parts.empty()) throw MultipartError("multipart body has no parts");
      return parts;
    }
    if (body.substr(pos, 2) != "\r\n") {
      throw MultipartError("multipart delimiter at byte " + std::to_string(pos) +
                           " is not followed by CRLF or '--'");
    }
    pos += 2;
    if (parts.size() == limits.max_parts) {
      throw MultipartError("multipart body has more than " + std::to_string(limits.max_parts) +
                           " parts");
    }
    const std::size_t header_end = find(body, "\r\n\r\n", pos);
    std::size_t header_len;
    if (body.substr(pos, 2) == "\r\n") {
      header_len = 0;  // a part without headers: rejected below (no Content-Disposition)
    } else if (header_end == std::string_view::npos) {
      throw MultipartError("multipart part " + std::to_string(parts.size() + 1) +
                           ": headers never end (no blank line)");
    } else {
      header_len = header_end - pos;
    }
    if (header_len > limits.max_header_bytes) {
      throw MultipartError("multipart part " + std::to_string(parts.size() + 1) +
                           ": headers longer than " + std::to_string(limits.max_header_bytes) +
                           " bytes");
    }
    MultipartPart part = parse_part_headers(body.substr(pos, header_len), parts.size());
    pos += header_len + (header_len == 0 ? 2 : 4);
    const std::size_t end = find(body, delimiter, pos);
    if (end == std::string_view::npos) {
      throw MultipartError("multipart part '" + part.name +
                           "' is not closed by the boundary (truncated body?)");
    }
    part.data = body.substr(pos, end - pos);
    parts.push_back(std::move(part));
    pos = end + delimiter.size();
  }
}

}  // namespace adit::server
