// Runs the real `cleanmap serve` binary as a child process on a free loopback port, for tests
// that talk HTTP to it. The binary is found through CLEANMAP_BINARY_DIR (set by CTest).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace cleanmap::testing {

inline std::string CleanmapBinary() {
  const char* dir = std::getenv("CLEANMAP_BINARY_DIR");
  return std::string(dir != nullptr ? dir : "build") + "/server/cleanmap";
}

class ServerProcess {
 public:
  // Starts `cleanmap serve --db DB --port 0 EXTRA...` and waits until it prints its address.
  explicit ServerProcess(const std::string& db, std::vector<std::string> extra = {}) {
    ::signal(SIGPIPE, SIG_IGN);  // a server that answers early and closes must not kill the test
    std::vector<std::string> args = {CleanmapBinary(), "serve", "--db", db, "--port", "0"};
    args.insert(args.end(), extra.begin(), extra.end());
    int out[2];
    if (::pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive a crashed test
      ::dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      ::close(out[1]);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(out[1]);
    stdout_ = out[0];
    port_ = WaitForPort();
  }
  ~ServerProcess() {
    if (pid_ > 0) Kill();
    if (stdout_ >= 0) ::close(stdout_);
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }

  // SIGTERM and wait; returns the exit status (or 128 + signal).
  int Terminate() { return SignalAndWait(SIGTERM); }
  void Kill() { SignalAndWait(SIGKILL); }

 private:
  int SignalAndWait(int signal_number) {
    if (pid_ <= 0) return -1;
    ::kill(pid_, signal_number);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  int WaitForPort() {
    std::string seen;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    const std::string marker = "serving http://127.0.0.1:";
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{stdout_, POLLIN, 0};
      if (::poll(&p, 1, 100) > 0) {
        char buf[256];
        const ssize_t n = ::read(stdout_, buf, sizeof buf);
        if (n <= 0) break;
        seen.append(buf, static_cast<size_t>(n));
        const size_t at = seen.find(marker);
        if (at != std::string::npos && seen.find('/', at + marker.size()) != std::string::npos) {
          return std::stoi(seen.substr(at + marker.size()));
        }
      }
    }
    throw std::runtime_error("cleanmap serve did not start; it printed: " + seen);
  }

  pid_t pid_ = -1;
  int stdout_ = -1;
  int port_ = 0;
};

}  // namespace cleanmap::testing
