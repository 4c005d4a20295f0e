#include "adit/io/atomic_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <string>

#include "adit/io/write.hpp"

namespace adit::io {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, const std::string& what, int err) {
  throw WriteError(path.string() + ": " + what +
                   (err ? ": " + std::string(std::strerror(err)) : ""));
}

// Writes through `write` to an already open stream; errno names a failed flush.
void write_stream(std::ofstream& out, const fs::path& path,
                  const std::function<void(std::ostream&)>& write) {
  errno = 0;
  write(out);
  if (out) out.flush();
  if (!out) fail(path, "write failed", errno);
}

void sync_file(const fs::path& file, const fs::path& path) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, "cannot reopen the written file", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) fail(path, "cannot flush to disk", err);
}

// A fresh temporary beside `path`, .NAME.tmp-PID-N, created exclusively with the mode a new
// file gets (0666 less the umask), so that the renamed file has the usual permissions.
fs::path make_temporary(const fs::path& path) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const auto seed =
      static_cast<unsigned long long>(std::chrono::steady_clock::now().time_since_epoch().count());
  for (unsigned long long n = 0;; ++n) {
    const fs::path tmp = dir / ("." + path.filename().string() + ".tmp-" +
                                std::to_string(::getpid()) + "-" + std::to_string(seed + n));
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return tmp;
    }
    if (errno != EEXIST || n > 100) fail(path, "cannot create a file in " + dir.string(), errno);
  }
}

}  // namespace

void write_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    if (fs::is_directory(status)) fail(path, "is a directory", 0);
    std::ofstream out(path, std::ios::binary);
    if (!out) fail(path, "cannot open for writing", errno);
    write_stream(out, path, write);
    return;
  }
  const fs::path tmp = make_temporary(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) fail(path, "cannot open " + tmp.string() + " for writing", errno);
      write_stream(out, path, write);
      out.close();
      if (!out) fail(path, "write failed", errno);
    }
    sync_file(tmp, path);
    if (::rename(tmp.c_str(), path.c_str()) != 0)
      fail(path, "cannot rename " + tmp.string() + " to it", errno);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace adit::io
