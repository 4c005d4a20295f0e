#pragma once
// Runs a real binary for integration tests: captures stdout and stderr, returns the
// exit code, kills it after a timeout (so a hang fails the test instead of stalling it).

#include <string>
#include <vector>

namespace adit::test {

struct CommandResult {
  int exit_code = -1;  ///< -1 when killed by a signal or the timeout
  bool timed_out = false;
  std::string out;
  std::string err;
};

CommandResult run_command(const std::vector<std::string>& argv, double timeout_s = 120.0);

}  // namespace adit::test
