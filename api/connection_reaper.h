// Cuts off HTTP connections that have been open too long. The server's read timeout bounds the
// gap between two bytes, not a whole request, so a client that trickles a byte every few seconds
// (slowloris) would hold a worker for as long as it likes; this bounds a connection's life.
#pragma once

#include <atomic>
#include <thread>

namespace cleanmap::api {

class ConnectionReaper {
 public:
  // Watches the process's sockets accepted on `port` (their local port), twice a second.
  ConnectionReaper(int port, double max_seconds);
  ~ConnectionReaper();
  ConnectionReaper(const ConnectionReaper&) = delete;
  ConnectionReaper& operator=(const ConnectionReaper&) = delete;

  int cut_off() const { return cut_off_.load(); }

 private:
  void Run();

  int port_;
  double max_seconds_;
  std::atomic<bool> stop_{false};
  std::atomic<int> cut_off_{0};
  std::thread thread_;
};

}  // namespace cleanmap::api
