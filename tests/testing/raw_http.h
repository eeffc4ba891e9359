// Raw HTTP over loopback for tests that send what no well-behaved client would: malformed,
// ambiguous, pipelined, trickled or endless requests, and read the reply byte for byte.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

namespace cleanmap::testing {

// A TCP connection to the server on loopback, or -1. Receives time out after `timeout_s`.
inline int ConnectToLoopback(int port, int timeout_s = 10) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return -1;
  }
  const timeval timeout{timeout_s, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  const int yes = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  return fd;
}

// Sends all of `bytes` unless the server closes first; returns the bytes sent.
inline size_t SendAll(int fd, const std::string& bytes) {
  size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
  }
  return sent;
}

// One whole reply (headers and Content-Length bytes of body) from `fd`, without waiting for the
// connection to close; what arrived if it closed or timed out first. Bytes after the reply stay
// in `*rest` (pipelined replies).
inline std::string ReadReply(int fd, std::string* rest = nullptr) {
  std::string reply = rest ? *rest : "";
  char buf[16384];
  while (true) {
    const size_t end = reply.find("\r\n\r\n");
    if (end != std::string::npos) {
      const size_t at = reply.find("Content-Length: ");
      const size_t length = at < end ? std::stoul(reply.substr(at + 16)) : 0;
      if (reply.size() >= end + 4 + length) {
        if (rest) *rest = reply.substr(end + 4 + length);
        return reply.substr(0, end + 4 + length);
      }
    }
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    reply.append(buf, static_cast<size_t>(n));
  }
  if (rest) rest->clear();
  return reply;
}

// Sends raw bytes, in pieces of `segment` bytes 1 ms apart if given (each its own TCP segment),
// and returns everything the server answered before closing.
inline std::string RawReply(int port, const std::string& bytes, size_t segment = 0) {
  const int fd = ConnectToLoopback(port);
  if (fd < 0) return "";
  for (size_t sent = 0; sent < bytes.size();) {
    const size_t piece = segment > 0 ? std::min(segment, bytes.size() - sent) : bytes.size() - sent;
    const ssize_t n = ::send(fd, bytes.data() + sent, piece, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
    if (segment > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::string reply;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) {
    reply.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return reply;
}

// Sends `bytes` (stopping if the server closes), then reads one whole reply: a reply the server
// sent before it read the rest of a request.
inline std::string ReplyBeforeTheRest(int port, const std::string& bytes) {
  const int fd = ConnectToLoopback(port);
  if (fd < 0) return "";
  SendAll(fd, bytes);
  std::string reply = ReadReply(fd);
  ::close(fd);
  return reply;
}

// The status code of a reply (0 if none).
inline int StatusOf(const std::string& reply) {
  return reply.size() < 12 || reply.rfind("HTTP/1.", 0) != 0 ? 0 : std::stoi(reply.substr(9, 3));
}

inline int RawStatus(int port, const std::string& bytes) { return StatusOf(RawReply(port, bytes)); }

}  // namespace cleanmap::testing
