#pragma once
// Bounds-checked access to an in-memory file, shared by the readers.
// Every read names the file and the offset when it runs past the end.

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "adit/io/read.hpp"

namespace adit::io::detail {

[[noreturn]] inline void fail(const std::string& name, const std::string& what) {
  throw ReadError(name + ": " + what);
}

class ByteReader {
 public:
  ByteReader(std::span<const std::byte> data, const std::string& name)
      : data_(data), name_(name) {}

  std::size_t size() const { return data_.size(); }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  const std::string& name() const { return name_; }
  std::span<const std::byte> data() const { return data_; }

  void seek(std::size_t offset, const char* what) {
    if (offset > data_.size())
      fail(name_, std::string(what) + " at offset " + std::to_string(offset) +
                      " lies past the end of the file (" + std::to_string(data_.size()) +
                      " bytes): truncated or corrupt");
    pos_ = offset;
  }

  std::span<const std::byte> bytes(std::size_t n, const char* what) {
    require(n, what);
    auto s = data_.subspan(pos_, n);
    pos_ += n;
    return s;
  }

  /// Reads a trivially copyable value stored little-endian (or big-endian if asked).
  template <class T>
  T read(const char* what, bool big_endian = false) {
    static_assert(std::is_trivially_copyable_v<T>);
    auto s = bytes(sizeof(T), what);
    return load<T>(s.data(), big_endian);
  }

  void require(std::size_t n, const char* what) const {
    if (n > remaining())
      fail(name_, std::string("file ends inside ") + what + " (needs " + std::to_string(n) +
                      " bytes at offset " + std::to_string(pos_) + ", " +
                      std::to_string(remaining()) + " left): truncated?");
  }

  template <class T>
  static T load(const std::byte* p, bool big_endian = false) {
    T v;
    if (big_endian != (std::endian::native == std::endian::big)) {
      std::byte tmp[sizeof(T)];
      for (std::size_t i = 0; i < sizeof(T); ++i) tmp[i] = p[sizeof(T) - 1 - i];
      std::memcpy(&v, tmp, sizeof(T));
    } else {
      std::memcpy(&v, p, sizeof(T));
    }
    return v;
  }

 private:
  std::span<const std::byte> data_;
  std::string name_;
  std::size_t pos_ = 0;
};

inline std::string_view as_chars(std::span<const std::byte> s) {
  return {reinterpret_cast<const char*>(s.data()), s.size()};
}

}  // namespace adit::io::detail
