// stride topic list|echo|hz: look at DDS topics (stride's or any ROS 2 node's) without ROS 2.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "app/node_support.hpp"
#include "bus/topics.hpp"
#include "config/config.hpp"
#include "msg/ros_messages.hpp"

namespace stride::app {
namespace {

using msg::MessageType;

// "sensor_msgs::msg::dds_::JointState_" -> "sensor_msgs/msg/JointState"; other names unchanged.
std::string ros_type_name(const std::string& dds) {
  const auto p = dds.find("::msg::dds_::");
  if (p == std::string::npos || !dds.ends_with("_")) return dds;
  return dds.substr(0, p) + "/msg/" + dds.substr(p + 13, dds.size() - p - 14);
}

std::string ros_topic_name(const std::string& dds) {
  return dds.starts_with("rt/") ? dds.substr(2) : dds;
}

struct Discovered {
  std::set<std::string> types;
  int writers = 0, readers = 0;
  bool reliable_writer = false;
};

class Discovery {
 public:
  void add(const bus::Endpoint& e) {
    std::lock_guard<std::mutex> lock(m_);
    Discovered& d = topics_[e.topic];
    d.types.insert(e.type);
    (e.writer ? d.writers : d.readers)++;
    if (e.writer && e.reliable) d.reliable_writer = true;
  }
  std::map<std::string, Discovered> snapshot() {
    std::lock_guard<std::mutex> lock(m_);
    return topics_;
  }

 private:
  std::mutex m_;
  std::map<std::string, Discovered> topics_;
};

template <std::size_t N>
std::string list(const std::array<double, N>& a, int n = N) {
  std::string s = "[";
  char buf[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.6g", i ? ", " : "", a[i]);
    s += buf;
  }
  return s + "]";
}

void print_header(const msg::HeaderData& h) {
  std::printf("header:\n  stamp: {sec: %d, nanosec: %u}\n  frame_id: '%.*s'\n", h.stamp.sec,
              h.stamp.nanosec, static_cast<int>(h.frame_id.size()), h.frame_id.data());
}

// Prints one message as ros2 topic echo would (YAML); false if it does not decode.
bool print_message(MessageType type, std::span<const std::uint8_t> b) {
  msg::HeaderData h;
  switch (type) {
    case MessageType::kObservation: {
      Observation o;
      if (!msg::decode_observation(b, o, &h)) return false;
      print_header(h);
      std::printf(
          "time: %.6f\njoint_position: %s\njoint_velocity: %s\npelvis_pitch: %.6g\n"
          "pelvis_pitch_rate: %.6g\npelvis_accel: %s\nboom_forward_speed: %.6g\n"
          "contact_right: %s\ncontact_left: %s\nbus_voltage: %.4g\nlink_ok: %s\n",
          o.time_s, list(o.joint_position_rad).c_str(), list(o.joint_velocity_radps).c_str(),
          o.pelvis_pitch_rad, o.pelvis_pitch_rate_radps, list(o.pelvis_accel_mps2).c_str(),
          o.boom_forward_speed_mps, o.contact_right ? "true" : "false",
          o.contact_left ? "true" : "false", o.bus_voltage_V, o.link_ok ? "true" : "false");
      return true;
    }
    case MessageType::kJointCommand: {
      JointCommand c;
      if (!msg::decode_joint_command(b, c, &h)) return false;
      print_header(h);
      std::printf("mode: %d\nposition: %s\nvelocity: %s\nkp: %s\nkd: %s\neffort: %s\n",
                  static_cast<int>(c.mode), list(c.q_des_rad).c_str(), list(c.qd_des_radps).c_str(),
                  list(c.kp_Nm_per_rad).c_str(), list(c.kd_Nms_per_rad).c_str(),
                  list(c.tau_ff_Nm).c_str());
      return true;
    }
    case MessageType::kJointState: {
      msg::JointStateData j;
      if (!msg::decode_joint_state(b, j)) return false;
      print_header(j.header);
      std::printf("name:\n");
      for (int i = 0; i < j.name_count; ++i) {
        std::printf("- %.*s\n", static_cast<int>(j.name[i].size()), j.name[i].data());
      }
      std::printf(
          "position: %s\nvelocity: %s\neffort: %s\n", list(j.position, j.position_count).c_str(),
          list(j.velocity, j.velocity_count).c_str(), list(j.effort, j.effort_count).c_str());
      return true;
    }
    case MessageType::kImu: {
      msg::ImuData m;
      if (!msg::decode_imu(b, m)) return false;
      print_header(m.header);
      std::printf(
          "orientation: {x: %.6g, y: %.6g, z: %.6g, w: %.6g}\n"
          "angular_velocity: %s\nlinear_acceleration: %s\n",
          m.orientation_xyzw[0], m.orientation_xyzw[1], m.orientation_xyzw[2],
          m.orientation_xyzw[3], list(m.angular_velocity).c_str(),
          list(m.linear_acceleration).c_str());
      return true;
    }
    case MessageType::kContactState: {
      msg::ContactData c;
      if (!msg::decode_contacts(b, c)) return false;
      print_header(c.header);
      std::printf("right: %s\nleft: %s\n", c.right ? "true" : "false", c.left ? "true" : "false");
      return true;
    }
    case MessageType::kWalkingState: {
      ControllerState s;
      if (!msg::decode_walking_state(b, s, &h)) return false;
      print_header(h);
      std::printf(
          "walk_state: %d  # %s\nstance: %d\nsteps: %d\nphase_time: %.4f\n"
          "velocity_desired: %.4g\nvelocity_command: %.4g\nlast_step_length: %.5g\n"
          "fault_flags: %u\n",
          static_cast<int>(s.walk_state), std::string(name(s.walk_state)).c_str(),
          static_cast<int>(s.stance), s.steps, s.phase_time_s, s.velocity_desired_mps,
          s.velocity_command_mps, s.last_step_length_m, s.fault_flags);
      return true;
    }
    case MessageType::kControllerTelemetry:
    case MessageType::kBackendTelemetry: {
      // The field names are the run's (log.mcap has them as the schema); here: the values.
      std::array<double, kMaxTelemetry> values{};
      for (std::size_t n = 0; n <= values.size(); ++n) {
        if (msg::decode_telemetry(b, {values.data(), n}, &h)) {
          print_header(h);
          std::printf("values: %s  # in the order of the run's telemetry names\n",
                      list(values, static_cast<int>(n)).c_str());
          return true;
        }
      }
      return false;
    }
    case MessageType::kSimTruth: {
      Diagnostics d;
      if (!msg::decode_sim_truth(b, d, &h)) return false;
      print_header(h);
      std::printf(
          "base_x: %.6g\nbase_z: %.6g\nbase_xd: %.6g\npitch: %.6g\ncom_x: %.6g\ncom_xd: %.6g\n"
          "q: %s\ntorque: %s\nvoltage: %s\nfoot_force: %s\npush_force: %s\ncollapsed: %s\n",
          d.base_x_m, d.base_z_m, d.base_xd_mps, d.pitch_rad, d.com_x_m, d.com_xd_mps,
          list(d.q_rad).c_str(), list(d.torque_Nm).c_str(), list(d.voltage_V).c_str(),
          list(d.foot_force_N).c_str(), list(d.push_force_N).c_str(),
          d.collapsed ? "true" : "false");
      return true;
    }
    case MessageType::kWrenchStamped: {
      msg::WrenchData w;
      if (!msg::decode_wrench_stamped(b, w)) return false;
      print_header(w.header);
      std::printf("wrench:\n  force: %s\n  torque: %s\n", list(w.force).c_str(),
                  list(w.torque).c_str());
      return true;
    }
  }
  return false;
}

// The DDS type of a topic: stride's own from the registry, any other from discovery.
std::string topic_type(const std::string& ros_topic, Discovery& disc, double timeout_s) {
  for (const auto& t : msg::kTopics) {
    if (t.name == ros_topic) return std::string(msg::message_type(t.type).dds_name);
  }
  const std::string dds = bus::dds_topic_name(ros_topic);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end && !stop_requested().load()) {
    const auto snap = disc.snapshot();
    if (auto it = snap.find(dds); it != snap.end() && it->second.writers > 0) {
      return *it->second.types.begin();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  throw config::ConfigError(ros_topic + ": no such topic seen within " + std::to_string(timeout_s) +
                            " s (try: stride topic list)");
}

}  // namespace

int cmd_topic(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const TopicArgs t = parse_topic_args(args);
  try {
    const bus::BusConfig bc = node_bus_config(t.node);
    install_stop_signals();
    Discovery disc;
    bus::Participant participant(bc, "stride_topic",
                                 [&disc](const bus::Endpoint& e) { disc.add(e); });
    if (t.verb == "list") {
      // Discovery has no "done": listen for a while (announcements repeat every few seconds).
      const double wait_s = t.seconds > 0 ? t.seconds : 3.0;
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
      while (std::chrono::steady_clock::now() < end && !stop_requested().load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      for (const auto& [topic, d] : disc.snapshot()) {
        if (!topic.starts_with("rt/")) continue;  // services (rq/, rr/) and DDS-only topics
        std::string types;
        for (const auto& ty : d.types) types += (types.empty() ? "" : ", ") + ros_type_name(ty);
        std::printf("%-24s %-32s %d writer(s)%s, %d reader(s)\n", ros_topic_name(topic).c_str(),
                    types.c_str(), d.writers,
                    d.writers == 0 ? "" : (d.reliable_writer ? " reliable" : " best effort"),
                    d.readers);
      }
      return 0;
    }
    const std::string type = topic_type(t.topic, disc, bc.discovery_timeout_s);
    const msg::MessageTypeInfo* info = msg::find_message_type(type);
    // Best effort matches both reliable and best-effort writers.
    // A deep local queue: a busy terminal must not turn into "lost" messages in hz.
    constexpr int kToolDepth = 1000;
    bus::Reader& r =
        participant.reader(t.topic, type, bus::Qos::kSensorData,
                           static_cast<std::uint32_t>(msg::kMaxMessageBytes), kToolDepth);
    bus::CdrSample sample(msg::kMaxMessageBytes);
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    long n = 0;
    std::deque<double> periods;  // the last kHzWindow periods, as ros2 topic hz
    constexpr std::size_t kHzWindow = 10000;
    double last_t = -1.0, last_report = 0.0;
    while (!stop_requested().load() && (t.seconds < 0 || elapsed() < t.seconds) &&
           (t.count < 0 || n < t.count)) {
      if (!r.wait(0.2, &stop_requested())) continue;
      while (r.take(sample) && (t.count < 0 || n < t.count)) {
        ++n;
        const double now = elapsed();
        if (t.verb == "echo") {
          if (info == nullptr || !print_message(info->type, {sample.bytes.data(), sample.size})) {
            std::printf("# %u bytes of %s (no decoder in stride)\n", sample.size, type.c_str());
          }
          std::printf("---\n");
          std::fflush(stdout);
        } else {
          if (last_t >= 0.0) periods.push_back(now - last_t);
          if (periods.size() > kHzWindow) periods.pop_front();
          last_t = now;
        }
      }
      if (t.verb == "hz" && elapsed() - last_report >= 1.0 && periods.size() > 1) {
        double mean = 0.0, sq = 0.0;
        for (double p : periods) mean += p;
        mean /= static_cast<double>(periods.size());
        for (double p : periods) sq += (p - mean) * (p - mean);
        const auto [mn, mx] = std::minmax_element(periods.begin(), periods.end());
        std::printf("average rate: %.3f Hz\n\tmin: %.6fs max: %.6fs std dev: %.6fs window: %zu\n",
                    1.0 / mean, *mn, *mx, std::sqrt(sq / static_cast<double>(periods.size())),
                    periods.size() + 1);
        std::fflush(stdout);
        last_report = elapsed();
      }
    }
    return 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride topic: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride topic: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
