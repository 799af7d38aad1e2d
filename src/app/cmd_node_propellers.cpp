// stride node propellers: the disturbance rig on the bus. Force requests (geometry_msgs/
// WrenchStamped on /stride/propeller_command: force.x along the track, force.z vertical, N) become
// PropellerCommand thrusts through the rig description's propeller directions; the firmware's
// telemetry (thrust after its ramp) is published as the applied force on /stride/push_force, as
// the sim publishes its propellers' force. A request the rig cannot meet (against a propeller's
// mounting: zero; beyond the thrust curve: its top) is said once per propeller on stderr, in the
// words a scheduled push's config error uses, and counted at the end (unlike a schedule in a
// file it arrives while the rig runs, so there is nothing to refuse before it starts). No
// request for propellers.request_timeout_s -> zero thrust; link loss, Ctrl-C or any error -> zero
// thrust and Disarm (the firmware's own failsafe is the backstop).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "app/hw_support.hpp"
#include "app/node_support.hpp"
#include "bus/participant.hpp"
#include "bus/topics.hpp"
#include "hw/propeller_client.hpp"
#include "log/mcap_log.hpp"
#include "model/rig_description.hpp"
#include "msg/ros_messages.hpp"

namespace stride::app {
namespace fs = std::filesystem;

namespace {
constexpr std::string_view kRequestTopic =
    msg::kTopics[static_cast<int>(msg::TopicId::kPropellerCommand)].name;
constexpr int kExitLinkLost = 3;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int run_propellers_node(const NodeArgs& a, const std::string& hw_file) {
  if (a.real_time || !a.log) {
    throw config::ConfigError("--no-log and --real-time do not apply to the propeller node");
  }
  // The rig's link from the hw file; the rig itself (thrust curve, directions) from the rig
  // description every simulated run uses (config/rig/default.yaml): one rig for sim and hardware.
  const fs::path hw_path = hw_file.empty() ? default_hw_file() : fs::path(hw_file);
  if (!fs::exists(hw_path)) throw config::ConfigError(hw_path.string() + ": no such file");
  const fs::path rig_path = config::find_config_file("rig/default.yaml");
  config::Config cfg = config::Config::from_string(
      "hw:\n  include: " + fs::absolute(hw_path).string() +
          "\nrig:\n  include: " + fs::absolute(rig_path).string() + "\n",
      "stride node propellers", ".");
  for (const auto& o : a.sets) cfg.set(o.key, o.value, o.source);
  const hw::HwParams hwp = hw::parse_hw_params(cfg.section("hw"));
  const model::RigDescription rig = model::parse_rig_description(cfg.section("rig"));
  cfg.check_all_used();
  if (!hwp.propellers.present) {
    throw config::ConfigError(hw_path.string() + ": no `propellers:` section (the rig's link)");
  }
  const hw::PropellerLinkParams& link = hwp.propellers;
  const protocol::PropellerConfigMsg pcfg = hw::propeller_config(rig, link);
  const double dir_h = rig.propeller(model::PropellerAxis::kHorizontal).direction;
  const double dir_v = rig.propeller(model::PropellerAxis::kVertical).direction;
  const bus::BusConfig bc = node_bus_config(a);

  bus::Participant participant(bc, "stride_propellers");
  bus::Reader& requests =
      participant.reader(kRequestTopic, bus::dds_type(msg::TopicId::kPropellerCommand),
                         bus::default_qos(msg::TopicId::kPropellerCommand), msg::kMaxMessageBytes);
  bus::TopicWriter applied(participant, msg::TopicId::kPushForce);
  CycleRecord record;  // what the applied-force message is encoded from (reused, no allocation)
  hw::SerialPort port;
  hw::PropellerClient client(port);
  hw::propeller_handshake(link, pcfg, port, client);
  std::fprintf(stderr,
               "stride node propellers: ARMED on %s (%d baud), %u-point thrust curve up to %.2f N; "
               "listening on %s; Ctrl-C stops\n",
               link.serial.device.c_str(), link.serial.baud, pcfg.points,
               static_cast<double>(pcfg.thrust_N[pcfg.points - 1]),
               std::string(kRequestTopic).c_str());

  // --out DIR: DIR/log.mcap with every request as received and every applied force as
  // published, log time = the message's header.stamp (as in every stride log).
  std::unique_ptr<log::McapLog> mcap;
  if (!a.out_dir.empty()) {
    fs::create_directories(a.out_dir);
    constexpr std::array kLogged = {msg::TopicId::kPropellerCommand, msg::TopicId::kPushForce};
    mcap = std::make_unique<log::McapLog>((fs::path(a.out_dir) / "log.mcap").string(),
                                          log::McapWriterOptions{}, kLogged);
  }
  std::array<std::uint8_t, msg::kMaxMessageBytes> encoded{};
  long logged = 0;

  bus::CdrSample sample(msg::kMaxMessageBytes);
  const auto t0 = std::chrono::steady_clock::now();
  double last_request_s = -1e9, last_telemetry_s = 0.0, next_send_s = 0.0;
  double want_h = 0.0, want_v = 0.0;
  std::array<long, model::kNumPropellers> unmet{};  // requests the rig could not meet
  long requests_taken = 0, published = 0, last_published_count = 0;
  msg::Stamp stamp;
  std::string why;
  int code = 0;
  try {
    while (!stop_requested().load()) {
      while (requests.take(sample)) {
        msg::WrenchData w;
        if (!msg::decode_wrench_stamped({sample.bytes.data(), sample.size}, w)) continue;
        ++requests_taken;
        last_request_s = seconds_since(t0);
        stamp = w.header.stamp;
        if (mcap) {
          mcap->write_message(msg::TopicId::kPropellerCommand, msg::to_seconds(stamp),
                              {sample.bytes.data(), sample.size});
          ++logged;
        }
        const double top = pcfg.thrust_N[pcfg.points - 1];
        // The ESCs do not reverse: a push against a propeller's direction is not possible.
        want_h = std::clamp(w.force[0] * dir_h, 0.0, top);
        want_v = std::clamp(w.force[2] * dir_v, 0.0, top);
        if (!std::isfinite(want_h) || !std::isfinite(want_v)) want_h = want_v = 0.0;
        // A request is a stream, not a file to refuse before the run: the rig gives what it
        // can (/stride/push_force shows it) and says, once per propeller, what it could not.
        const double requested[] = {w.force[0], w.force[2]}, sent[] = {want_h, want_v};
        for (int p = 0; p < model::kNumPropellers; ++p) {
          if (!std::isfinite(requested[p])) continue;
          const std::string problem =
              rig.request_problem(static_cast<model::PropellerAxis>(p), requested[p]);
          if (problem.empty() || unmet[p]++ > 0) continue;
          std::fprintf(stderr,
                       "stride node propellers: %s force.%s: %s; sending %.3f N (said once per "
                       "propeller)\n",
                       std::string(kRequestTopic).c_str(), p == 0 ? "x" : "z", problem.c_str(),
                       sent[p]);
        }
      }
      const double now = seconds_since(t0);
      if (now - last_request_s > link.request_timeout_s) want_h = want_v = 0.0;
      if (now >= next_send_s) {
        client.send_thrust(want_h, want_v);
        next_send_s = now + link.command_period_s;
      }
      const int n = client.poll(
          static_cast<int>(std::max(0.0, std::min(next_send_s - seconds_since(t0), 0.005)) * 1e6));
      if (n < 0) {
        why = link.serial.device + ": " + port.last_error();
        code = kExitLinkLost;
        break;
      }
      if (client.telemetry_count() != last_published_count) {
        last_published_count = client.telemetry_count();
        last_telemetry_s = seconds_since(t0);
        const auto& t = client.telemetry();
        if (t.status & protocol::kPropFailsafe) {
          why = "firmware failsafe (no PropellerCommand within " +
                std::to_string(link.failsafe_ms) + " ms)";
          code = kExitLinkLost;
          break;
        }
        record.has_diag = true;
        Diagnostics& d = record.diag;
        d.push_force_N = {dir_h * t.thrust_mN[0] * 1e-3, dir_v * t.thrust_mN[1] * 1e-3};
        const double ts = requests_taken > 0 ? msg::to_seconds(stamp) : last_telemetry_s;
        record.obs.time_s = ts;
        if (applied.publish(record)) {
          ++published;
        }
        if (mcap) {
          const std::size_t n = msg::encode_push_force(d, ts, encoded);
          mcap->write_message(msg::TopicId::kPushForce, ts, {encoded.data(), n});
          ++logged;
        }
      } else if (seconds_since(t0) - last_telemetry_s > link.telemetry_timeout_s) {
        why = link.serial.device + ": no propeller telemetry for " +
              std::to_string(link.telemetry_timeout_s) + " s";
        code = kExitLinkLost;
        break;
      }
    }
  } catch (...) {
    hw::propeller_safe_stop(client, static_cast<int>(link.ack_timeout_s * 1e6));
    throw;
  }
  // What the rig did last while it ran (the telemetry after the stop shows zero).
  const protocol::PropellerTelemetryMsg t = client.telemetry();
  hw::propeller_safe_stop(client, static_cast<int>(link.ack_timeout_s * 1e6));
  const auto& after = client.telemetry();
  std::printf("propellers: %s; %ld requests, %ld applied-force messages in %.1f s\n",
              code ? ("LINK LOST: " + why).c_str() : "stopped", requests_taken, published,
              seconds_since(t0));
  if (unmet[0] + unmet[1] > 0) {
    std::printf(
        "not met: %ld horizontal, %ld vertical requests beyond the rig's thrust or "
        "against a propeller's mounting\n",
        unmet[0], unmet[1]);
  }
  std::printf("link: %s\n", client.stats().summary().c_str());
  if (mcap) {
    mcap->close();
    std::printf("log: %ld messages -> %s\n", logged,
                (fs::path(a.out_dir) / "log.mcap").string().c_str());
  }
  std::printf("last telemetry: throttle %u %u, thrust %.3f %.3f N, status %s\n", t.throttle[0],
              t.throttle[1], t.thrust_mN[0] * 1e-3, t.thrust_mN[1] * 1e-3,
              hw::describe_propeller_status(t.status).c_str());
  std::printf("after stop: throttle %u %u, status %s\n", after.throttle[0], after.throttle[1],
              hw::describe_propeller_status(after.status).c_str());
  return code;
}

}  // namespace stride::app
