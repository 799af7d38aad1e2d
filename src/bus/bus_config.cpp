#include "bus/bus_config.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <cstdlib>

namespace stride::bus {
namespace {

// ROS 2 allows domains 0..232 (the RTPS port arithmetic overflows 16 bits above that).
constexpr int kMaxDomain = 232;

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

Peer parse_peer(const config::Section& bus, const std::string& text) {
  Peer p;
  const auto colon = text.find(':');
  p.address = text.substr(0, colon);
  if (!is_ipv4(p.address)) {
    bus.fail("initial_peers", "'" + text + "' is not an IPv4 address (a.b.c.d or a.b.c.d:port)");
  }
  if (colon != std::string::npos) {
    const std::string port = text.substr(colon + 1);
    unsigned v = 0;
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), v);
    if (ec != std::errc() || end != port.data() + port.size() || v == 0 || v > 65535) {
      bus.fail("initial_peers", "'" + text + "': port must be 1..65535");
    }
    p.port = static_cast<std::uint16_t>(v);
  }
  return p;
}

}  // namespace

std::string_view name(Transport t) {
  switch (t) {
    case Transport::kLoopbackShm:
      return "loopback_shm";
    case Transport::kLoopback:
      return "loopback";
    case Transport::kShm:
      return "shm";
    case Transport::kUdp:
      return "udp";
  }
  return "?";
}

BusConfig parse_bus_config(const config::Section& bus, const char* env_domain,
                           bool domain_from_set) {
  BusConfig c;
  c.domain_id = bus.integer("domain_id", 0, kMaxDomain);
  c.domain_source = domain_from_set ? "--set bus.domain_id" : bus.key_path("domain_id");
  if (!domain_from_set && env_domain != nullptr && *env_domain != '\0') {
    int v = -1;
    const std::string s = env_domain;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < 0 || v > kMaxDomain) {
      throw config::ConfigError("ROS_DOMAIN_ID='" + s + "': must be an integer in [0, 232]");
    }
    c.domain_id = v;
    c.domain_source = "ROS_DOMAIN_ID";
  }
  const std::string transport = bus.choice("transport", {"loopback_shm", "loopback", "shm", "udp"});
  if (transport == "loopback_shm") c.transport = Transport::kLoopbackShm;
  if (transport == "loopback") c.transport = Transport::kLoopback;
  if (transport == "shm") c.transport = Transport::kShm;
  if (transport == "udp") c.transport = Transport::kUdp;
  c.udp_interfaces = bus.strings("udp_interfaces");
  for (const auto& a : c.udp_interfaces) {
    if (!is_ipv4(a)) bus.fail("udp_interfaces", "'" + a + "' is not an IPv4 address");
  }
  if (c.transport == Transport::kUdp && c.udp_interfaces.empty()) {
    bus.fail("udp_interfaces", "transport udp needs at least one interface address");
  }
  if (c.transport != Transport::kUdp && !c.udp_interfaces.empty()) {
    bus.fail("udp_interfaces", "only used with transport: udp (transport is " + transport + ")");
  }
  for (const auto& s : bus.strings("initial_peers")) c.initial_peers.push_back(parse_peer(bus, s));
  c.max_peer_participants = bus.integer("max_peer_participants", 1, 120);
  // Below the 20 s lease: a peer that misses several announcements must not be dropped.
  c.announcement_period_s = bus.number("announcement_period_s", 0.1, 10.0);
  c.discovery_timeout_s = bus.number("discovery_timeout_s", 0.1, 3600.0);
  c.observation_timeout_s = bus.number("observation_timeout_s", 0.01, 3600.0);
  c.command_timeout_s = bus.number("command_timeout_s", 0.01, 3600.0);
  c.sensor_depth = bus.integer("sensor_depth", 1, 1000);
  c.lockstep_depth = bus.integer("lockstep_depth", 1, 1000);
  return c;
}

BusConfig load_bus_config(const std::filesystem::path& path,
                          const std::vector<std::pair<std::string, std::string>>& sets) {
  config::Config cfg = config::Config::load_file(path);
  bool domain_set = false;
  for (const auto& [key, value] : sets) {
    cfg.set(key, value, "--set");
    if (key == "bus.domain_id") domain_set = true;
  }
  BusConfig c = parse_bus_config(cfg.section("bus"), std::getenv("ROS_DOMAIN_ID"), domain_set);
  cfg.check_all_used();
  return c;
}

std::filesystem::path default_bus_config_path() {
  return config::find_config_file("bus/default.yaml");
}

std::vector<std::pair<std::string, std::string>> take_bus_sets(
    std::vector<std::pair<std::string, std::string>>& sets) {
  std::vector<std::pair<std::string, std::string>> bus, rest;
  for (auto& kv : sets) (kv.first.starts_with("bus.") ? bus : rest).push_back(std::move(kv));
  sets = std::move(rest);
  return bus;
}

}  // namespace stride::bus
