#pragma once
// A read-only memory mapping of a whole file (POSIX mmap), movable, unmapped on
// destruction. Zero-length files map to an empty span.

#include <cstddef>
#include <filesystem>
#include <span>

namespace adit::io {

class MappedFile {
 public:
  /// Maps `path`; throws ReadError naming the file when it cannot be opened or mapped.
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::span<const std::byte> bytes() const { return {data_, size_}; }
  std::size_t size() const { return size_; }

 private:
  void release() noexcept;
  const std::byte* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace adit::io
