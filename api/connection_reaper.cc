#include "api/connection_reaper.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <utility>

namespace cleanmap::api {
namespace {

// The local port of a connected TCP socket `fd`, or -1 (not a socket, listening, not TCP/IP).
int AcceptedOnPort(int fd) {
  sockaddr_storage local{}, peer{};
  socklen_t length = sizeof local;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &length) != 0) return -1;
  length = sizeof peer;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &length) != 0) return -1;
  if (local.ss_family == AF_INET) return ntohs(reinterpret_cast<sockaddr_in*>(&local)->sin_port);
  if (local.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&local)->sin6_port);
  return -1;
}

}  // namespace

ConnectionReaper::ConnectionReaper(int port, double max_seconds)
    : port_(port), max_seconds_(max_seconds), thread_([this] { Run(); }) {}

ConnectionReaper::~ConnectionReaper() {
  stop_ = true;
  thread_.join();
}

void ConnectionReaper::Run() {
  using Clock = std::chrono::steady_clock;
  // (fd, inode) -> first seen: the inode tells a reused descriptor number from the old one.
  std::map<std::pair<int, ino_t>, Clock::time_point> first_seen;
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const auto now = Clock::now();
    std::map<std::pair<int, ino_t>, Clock::time_point> seen;
    DIR* dir = ::opendir("/proc/self/fd");
    if (dir == nullptr) continue;
    while (const dirent* entry = ::readdir(dir)) {
      const int fd = std::atoi(entry->d_name);
      struct stat st {};
      if (fd <= 2 || ::fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
      if (AcceptedOnPort(fd) != port_) continue;
      const auto key = std::make_pair(fd, st.st_ino);
      const auto it = first_seen.find(key);
      const Clock::time_point since = it == first_seen.end() ? now : it->second;
      if (std::chrono::duration<double>(now - since).count() > max_seconds_) {
        // The worker blocked on it sees the end of the stream and closes it itself.
        ::shutdown(fd, SHUT_RDWR);
        ++cut_off_;
        continue;
      }
      seen.emplace(key, since);
    }
    ::closedir(dir);
    first_seen = std::move(seen);
  }
}

}  // namespace cleanmap::api
