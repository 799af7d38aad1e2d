// DDS settings of one stride process: transport, discovery peers, domain and lockstep timeouts.
// Read from config/bus/default.yaml (or another file) with --set bus.<key>=<value> overrides.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "config/config.hpp"

namespace stride::bus {

enum class Transport {
  kLoopbackShm,  ///< UDPv4 bound to 127.0.0.1 + shared memory (default)
  kLoopback,     ///< UDPv4 bound to 127.0.0.1
  kShm,          ///< shared memory only
  kUdp,          ///< UDPv4 on the listed interfaces (explicit user choice: leaves the host)
};
std::string_view name(Transport t);

struct Peer {
  std::string address;     ///< IPv4 dotted quad
  std::uint16_t port = 0;  ///< 0: the first max_peer_participants participant ports of the domain
};

struct BusConfig {
  int domain_id = 0;
  std::string domain_source = "default";  ///< where domain_id came from (file, --set, env)
  Transport transport = Transport::kLoopbackShm;
  std::vector<std::string> udp_interfaces;
  std::vector<Peer> initial_peers;
  int max_peer_participants = 10;
  double announcement_period_s = 1.0;
  double discovery_timeout_s = 15.0;
  double observation_timeout_s = 2.0;
  double command_timeout_s = 2.0;
  int sensor_depth = 5;
  int lockstep_depth = 10;
};

/// Validates the `bus` section. `env_domain` is ROS_DOMAIN_ID's value (nullptr when unset); it
/// wins over the file but not over a --set of bus.domain_id (`domain_from_set`).
/// Throws config::ConfigError naming file, key and what is allowed.
BusConfig parse_bus_config(const config::Section& bus, const char* env_domain,
                           bool domain_from_set = false);

/// Loads a bus file, applies ("bus.key", "value") overrides, reads ROS_DOMAIN_ID from the
/// environment and rejects unknown keys.
BusConfig load_bus_config(const std::filesystem::path& path,
                          const std::vector<std::pair<std::string, std::string>>& sets);

/// The default bus file: config/bus/default.yaml of the working directory, else of the source tree.
std::filesystem::path default_bus_config_path();

/// Splits "--set" pairs into bus.* (returned) and the rest (left in `sets`).
std::vector<std::pair<std::string, std::string>> take_bus_sets(
    std::vector<std::pair<std::string, std::string>>& sets);

}  // namespace stride::bus
