#include <cstdio>
#include <cstring>

#include "adit/map/crc32c.hpp"
#include "package_format.hpp"

namespace adit::map::detail {

namespace {

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", v);
  return buf;
}

std::uint64_t dtype_size(std::uint32_t dtype) {
  switch (static_cast<DType>(dtype)) {
    case DType::f32:
      return 4;
    case DType::u8:
      return 1;
  }
  return 0;
}

class Checker {
 public:
  Checker(const std::string& name, std::vector<ChecksumCheck>* checks)
      : name_(name), checks_(checks) {}
  [[noreturn]] void fail(const std::string& what) const { throw PackageError(name_ + ": " + what); }
  void crc(const std::string& what, std::uint32_t stored, std::span<const std::byte> bytes) const {
    const std::uint32_t computed = crc32c(bytes);
    if (checks_) {
      checks_->push_back({what, stored, computed});
    } else if (stored != computed) {
      fail(what + " checksum mismatch (stored " + hex(stored) + ", computed " + hex(computed) +
           "): the file is corrupt");
    }
  }

 private:
  const std::string& name_;
  std::vector<ChecksumCheck>* checks_;
};

}  // namespace

std::string section_name(const SectionEntry& s) {
  return std::string(s.name, strnlen(s.name, sizeof s.name));
}

std::string_view dtype_name(std::uint32_t dtype) {
  switch (static_cast<DType>(dtype)) {
    case DType::f32:
      return "f32";
    case DType::u8:
      return "u8";
  }
  return "?";
}

Layout parse_layout(std::span<const std::byte> bytes, const std::string& name,
                    std::vector<ChecksumCheck>* checks) {
  const Checker check(name, checks);
  Layout L;
  const std::uint64_t n = bytes.size();
  if (n < sizeof(FileHeader)) {
    if (n >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
      check.fail("not an Adit map package (wrong magic)");
    check.fail("truncated: " + std::to_string(n) + " bytes, less than the 64-byte file header");
  }
  std::memcpy(&L.header, bytes.data(), sizeof L.header);
  const FileHeader& h = L.header;
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    check.fail("not an Adit map package (wrong magic; expected \"ADITMAP\")");
  if (h.version != kFormatVersion)
    check.fail("map package format version " + std::to_string(h.version) +
               "; this build reads version " + std::to_string(kFormatVersion) +
               " (rebuild the map with this adit-map pack)");
  check.crc("file header", h.header_crc, bytes.first(offsetof(FileHeader, header_crc)));
  if (h.header_bytes != sizeof(FileHeader)) check.fail("file header has a wrong size field");
  if (h.file_size > n)
    check.fail("truncated: the header says " + std::to_string(h.file_size) +
               " bytes, the file has " + std::to_string(n));
  if (h.file_size < n)
    check.fail("has " + std::to_string(n - h.file_size) + " bytes after its end (the header says " +
               std::to_string(h.file_size) + ")");
  const std::uint64_t body_end = n - sizeof(Footer);
  if (n < sizeof(FileHeader) + sizeof(Footer)) check.fail("too small to hold header and footer");
  std::memcpy(&L.footer, bytes.data() + body_end, sizeof L.footer);
  if (std::memcmp(L.footer.magic, kEndMagic, sizeof kEndMagic) != 0)
    check.fail("footer is missing or damaged (no \"ADITEND\" at the end)");
  check.crc("footer", L.footer.footer_crc, bytes.subspan(body_end, offsetof(Footer, footer_crc)));

  // Section table.
  if (h.section_count > kMaxSections)
    check.fail("section table claims " + std::to_string(h.section_count) + " sections");
  const std::uint64_t table_bytes = std::uint64_t{h.section_count} * sizeof(SectionEntry);
  if (h.table_offset < sizeof(FileHeader) || h.table_offset > body_end ||
      table_bytes > body_end - h.table_offset)
    check.fail("section table lies outside the file");
  const auto table = bytes.subspan(h.table_offset, table_bytes);
  check.crc("section table", h.table_crc, table);
  L.sections.resize(h.section_count);
  if (table_bytes) std::memcpy(L.sections.data(), table.data(), table_bytes);

  // JSON header.
  if (h.json_offset < sizeof(FileHeader) || h.json_offset > body_end ||
      h.json_size > body_end - h.json_offset)
    check.fail("JSON header lies outside the file");
  L.json = bytes.subspan(h.json_offset, h.json_size);
  check.crc("JSON header", h.json_crc, L.json);

  for (const auto& s : L.sections) {
    if (strnlen(s.name, sizeof s.name) == sizeof s.name || s.name[0] == '\0')
      check.fail("a section has an unterminated or empty name");
    const std::string sname = section_name(s);
    const std::uint64_t es = dtype_size(s.dtype);
    if (es == 0) check.fail("section '" + sname + "' has an unknown element type");
    if (s.offset % kAlign != 0 || s.offset < sizeof(FileHeader) || s.offset > body_end ||
        s.size > body_end - s.offset)
      check.fail("section '" + sname + "' lies outside the file or is misaligned");
    const std::uint64_t per = es * s.components;
    if (s.components == 0 || (s.count != 0 && per > s.size / s.count) || s.count * per != s.size)
      check.fail("section '" + sname + "' size " + std::to_string(s.size) +
                 " disagrees with its count and components");
    check.crc("section " + sname, s.crc, bytes.subspan(s.offset, s.size));
  }
  check.crc("file", L.footer.file_crc, bytes.first(body_end));
  return L;
}

}  // namespace adit::map::detail
