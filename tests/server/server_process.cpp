#include "server_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace adit::test {

std::string server_binary() {
  return std::string(ADIT_BINARY_DIR) + "/server/adit-server";
}
std::string client_binary() {
  return std::string(ADIT_BINARY_DIR) + "/client/adit";
}

ServerProcess::ServerProcess(const std::vector<std::string>& args, double startup_s,
                             const std::vector<std::string>& env) {
  char tmpl[] = "/tmp/adit-server-err-XXXXXX";
  const int err_fd = ::mkstemp(tmpl);
  if (err_fd < 0) throw std::runtime_error("mkstemp failed");
  err_path_ = tmpl;
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
  std::vector<std::string> argv{server_binary(), "--listen", "127.0.0.1:0"};
  argv.insert(argv.end(), args.begin(), args.end());
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    ::dup2(pipe_fds[1], 1);
    ::dup2(err_fd, 2);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    ::unsetenv("ADIT_TOKEN");
    for (const auto& e : env) ::putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> cargv;
    for (auto& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    ::execv(cargv[0], cargv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  ::close(err_fd);
  out_fd_ = pipe_fds[0];
  const std::regex line(R"(listening on http://127\.0\.0\.1:(\d+))");
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int>(startup_s * 1000));
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{out_fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      char buf[4096];
      const ssize_t n = ::read(out_fd_, buf, sizeof buf);
      if (n <= 0) break;  // the server exited
      out_.append(buf, static_cast<std::size_t>(n));
      std::smatch m;
      if (std::regex_search(out_, m, line)) {
        port_ = static_cast<unsigned short>(std::stoi(m[1]));
        ::fcntl(out_fd_, F_SETFL, O_NONBLOCK);
        return;
      }
    }
  }
  terminate(5);
  throw std::runtime_error("adit-server did not print its port; output:\n" + output());
}

ServerProcess::~ServerProcess() {
  if (!exited_) terminate(10);
  if (out_fd_ >= 0) ::close(out_fd_);
  if (!err_path_.empty()) ::unlink(err_path_.c_str());
}

bool ServerProcess::running() const {
  if (exited_) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
  exited_ = true;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return false;
}

void ServerProcess::signal_terminate() {
  if (!exited_) ::kill(pid_, SIGTERM);
}

int ServerProcess::terminate(double timeout_s) {
  if (exited_) return exit_code_;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      exited_ = true;
      exit_code_ = -1;
      return exit_code_;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  exited_ = true;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return exit_code_;
}

std::string ServerProcess::output() const {
  if (out_fd_ >= 0) {
    char buf[4096];
    ssize_t n;
    while ((n = ::read(out_fd_, buf, sizeof buf)) > 0) {
      out_.append(buf, static_cast<std::size_t>(n));
    }
  }
  const std::string all = out_;
  std::ifstream err(err_path_);
  std::stringstream ss;
  ss << err.rdbuf();
  return all + ss.str();
}

}  // namespace adit::test
