#include "server/serve.h"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>

#include "api/routes.h"
#include "common/errors.h"
#include "server/data_paths.h"

namespace cleanmap::server {

int Serve(const ServerConfig& config, std::ostream& out) {
  // Block the stop signals in every thread (the worker pool inherits this mask); one thread
  // waits for them synchronously and stops the server from ordinary code.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  // A client that hangs up while we write must cost an error code, not the process.
  signal(SIGPIPE, SIG_IGN);

  mapstore::MapStore store(config.store);
  api::ApiContext context(store, config.api, config.pipeline);
  try {
    // A detector that cannot load fails the start, not every frame after it.
    context.ingest.CheckDetectors();
  } catch (const ModelUnavailable& e) {
    std::cerr << "cleanmap serve: cannot start: " << e.what() << std::endl;
    return 6;
  }
  const auto router = api::BuildRouter(context);
  api::HttpServer http(*router, config.http);
  const int port = http.Bind();
  out << "cleanmap serving http://" << config.http.bind << ":" << port << "/ (database "
      << config.store.path << ", data " << DataRoot().string() << ")" << std::endl;

  std::atomic<int> received{0};
  std::atomic<bool> serving_done{false};
  std::thread waiter([&] {
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
    if (serving_done) return;  // woken by the main thread below
    received = signal_number;
    // A signal that lands before the listen loop runs would be lost by one Stop(): repeat.
    while (!serving_done) {
      http.Stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  http.Serve();
  serving_done = true;
  if (received == 0) pthread_kill(waiter.native_handle(), SIGTERM);  // Serve ended by itself
  waiter.join();
  out << "cleanmap stopped" << (received != 0 ? " on signal " + std::to_string(received) : "")
      << std::endl;
  return 0;
}

}  // namespace cleanmap::server
