#include "app/node_support.hpp"

#include <csignal>

#include "config/config.hpp"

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

NodeArgs parse_node_args(const std::vector<std::string>& args, bool need_scenario) {
  NodeArgs a;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& s = args[i];
    auto value = [&](const char* opt) -> std::string {
      if (i + 1 >= args.size()) throw config::ConfigError(std::string(opt) + ": needs a value");
      return args[++i];
    };
    if (s == "--duration") {
      a.sets.emplace_back("scenario.duration_s", value("--duration"));
    } else if (s == "--seed") {
      a.sets.emplace_back("scenario.seed", value("--seed"));
    } else if (s == "--out") {
      a.out_dir = value("--out");
    } else if (s == "--no-log") {
      a.log = false;
    } else if (s == "--real-time") {
      a.real_time = true;
    } else if (s == "--bus") {
      a.bus_file = value("--bus");
    } else if (s == "--set") {
      const std::string kv = value("--set");
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw config::ConfigError("--set " + kv + ": expected key=value");
      }
      a.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (s.starts_with("--")) {
      throw config::ConfigError(s + ": unknown option (see: stride help)");
    } else if (a.scenario.empty() && need_scenario) {
      a.scenario = s;
    } else {
      throw config::ConfigError(s + ": unexpected argument");
    }
  }
  if (need_scenario && a.scenario.empty()) {
    throw config::ConfigError("missing <scenario.yaml|name> (see: stride help)");
  }
  a.bus_sets = bus::take_bus_sets(a.sets);
  return a;
}

bus::BusConfig node_bus_config(const NodeArgs& a) {
  return bus::load_bus_config(
      a.bus_file.empty() ? bus::default_bus_config_path() : std::filesystem::path(a.bus_file),
      a.bus_sets);
}

}  // namespace stride::app
