#include "app/node_support.hpp"

#include <csignal>

namespace stride::app {
namespace {

// A signal handler can reach only static storage; this flag is the one global of the tool.
std::atomic<bool> g_stop{false};

void on_node_stop_signal(int) { g_stop.store(true); }

}  // namespace

const std::atomic<bool>& stop_requested() { return g_stop; }

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_node_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bus::BusConfig node_bus_config(const NodeArgs& a) {
  return bus::load_bus_config(
      a.bus_file.empty() ? bus::default_bus_config_path() : std::filesystem::path(a.bus_file),
      a.bus_sets);
}

}  // namespace stride::app
