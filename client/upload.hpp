#pragma once
// Building a localize upload: the scan as application/octet-stream, or multipart/form-data
// with the scan, the trajectory and the options when a trajectory is given.

#include <filesystem>
#include <optional>
#include <string>

namespace adit::client {

struct LocalizeArgs {
  std::string map;
  std::filesystem::path scan;
  std::optional<std::filesystem::path> trajectory;
  bool gravity_aligned = false;
  std::string prior;       ///< "E,N,H,R" or empty
  std::string format;      ///< empty: the server detects it
  int max_hypotheses = 0;  ///< 0: the server's default
  int timeout_ms = 0;      ///< 0: the server's default
};

struct Upload {
  std::string path;  ///< /v1/maps/{map}/localize?...
  std::string content_type;
  std::string body;
};

/// Reads the files and builds the request; throws UsageError (missing or unreadable
/// file, bad --prior).
Upload build_upload(const LocalizeArgs& args);

/// Shows upload progress on stderr: a bar on a terminal, plain lines otherwise.
class ProgressDisplay {
 public:
  ProgressDisplay(std::string what, bool terminal) : what_(std::move(what)), terminal_(terminal) {}
  void update(std::size_t sent, std::size_t total);
  void done();

 private:
  std::string what_;
  bool terminal_;
  int last_step_ = -1;
  bool finished_ = false;
};

}  // namespace adit::client
