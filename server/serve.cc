#include "server/serve.h"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>

#include "api/access_log.h"
#include "api/routes.h"
#include "common/clock.h"
#include "common/errors.h"
#include "server/data_paths.h"
#include "server/raw_data_retention.h"
#include "server/store_options.h"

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
  // The first pass runs now, on its own thread: a large backlog does not delay serving.
  RawDataRetention retention(store, config.api.raw_retention_days, std::chrono::hours(1),
                             std::cerr);
  const auto router = api::BuildRouter(context);
  api::AccessLog access_log(std::cerr, DefaultClock());
  if (config.http.access_log) router->SetAccessLog(&access_log);
  api::HttpServer http(*router, config.http);
  const int port = http.Bind();
  out << "cleanmap serving http://" << config.http.bind << ":" << port << "/ (database "
      << mapstore::RedactedUrl(config.store.path) << ", data " << DataRoot().string() << ")"
      << std::endl;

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

namespace {

int ServeCommand(const CommandLine& cl, std::ostream& out) {
  ServerConfig config = DefaultServerConfig();
  if (const auto file = cl.Optional("--config")) ApplyConfigFile(*file, &config);
  const mapstore::MapStoreConfig store = StoreConfig(cl, StoreAccess::kCreate);
  config.store.path = store.path;
  if (cl.Optional("--footprint-radius")) config.store.human = store.human;
  config.http.port = cl.Integer("--port", config.http.port);
  config.http.bind = cl.Optional("--bind").value_or(config.http.bind);
  config.http.threads = cl.Integer("--threads", config.http.threads);
  config.http.web_root = cl.Optional("--web").value_or(config.http.web_root);
  ValidateConfig(config);
  return Serve(config, out);
}

}  // namespace

std::vector<CommandSpec> ServeCommands() {
  return {{"serve",
           "Serve the REST API and the tablet page until SIGTERM or SIGINT",
           {RequiredOption("--db", "the map store (SQLite file; created when missing)"),
            Option("--port", "TCP port (default 8080)"),
            Option("--bind", "address to listen on (default 127.0.0.1: loopback only)"),
            Option("--config", "server config file (JSON, see the README)"),
            Option("--web", "folder of the tablet page (default: the shipped one)"),
            Option("--threads", "HTTP worker threads"),
            Option("--footprint-radius", "how far around a person a cell counts as occupied, m")},
           "",
           ServeCommand}};
}

}  // namespace cleanmap::server
