#pragma once
// Runs the real adit-server binary for integration tests: starts it with
// --listen 127.0.0.1:0 (plus the caller's arguments), reads the port from its
// "listening on http://127.0.0.1:PORT" line, and stops it with SIGTERM.

#include <sys/types.h>
#include <string>
#include <vector>

namespace adit::test {

std::string server_binary();  ///< ${ADIT_BINARY_DIR}/server/adit-server
std::string client_binary();  ///< ${ADIT_BINARY_DIR}/client/adit

class ServerProcess {
 public:
  /// Starts the server; throws std::runtime_error (with its stderr) when it exits or
  /// prints no port within `startup_s`.
  explicit ServerProcess(const std::vector<std::string>& args, double startup_s = 60,
                         const std::vector<std::string>& env = {});
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  unsigned short port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  /// Sends SIGTERM and waits; returns the exit code (-1 when killed by a signal or after
  /// `timeout_s`, when it is killed).
  int terminate(double timeout_s = 30);
  /// Sends SIGTERM without waiting.
  void signal_terminate();
  /// Everything the server wrote to stdout and stderr so far (after terminate: all).
  std::string output() const;
  bool running() const;

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  mutable std::string out_;
  std::string err_path_;
  unsigned short port_ = 0;
  mutable int exit_code_ = -1;
  mutable bool exited_ = false;
};

}  // namespace adit::test
