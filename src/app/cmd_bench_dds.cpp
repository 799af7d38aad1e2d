// stride bench dds: one-hop latency of /stride/observation between two processes on this host,
// with the transport of the bus config (default: UDP on 127.0.0.1 + shared memory).
//
// The sender (a child process, `stride bench dds --role sender`) stamps each observation's time
// field with CLOCK_MONOTONIC just before encoding; the receiver subtracts it from its own
// CLOCK_MONOTONIC after decoding. Both clocks are the same kernel clock, so the difference is the
// whole hop: encode, DDS write, transport, DDS read, decode.
//
// Then the lockstep round trip, what each cycle of a split run pays: this process publishes an
// observation and waits for the joint command stamped with its time from a child echo
// (`--role echo`, standing in for the controller node).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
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

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

int run_sender(const BenchDdsArgs& b, const bus::BusConfig& bc) {
  bus::Participant p(bc, "stride_bench_sender");
  bus::TopicWriter w(p, msg::TopicId::kObservation);
  if (!w.writer().wait_for_match(bc.discovery_timeout_s, 1, &stop_requested())) return 3;
  const long n = static_cast<long>(b.seconds * b.rate_hz);
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / b.rate_hz));
  auto next = std::chrono::steady_clock::now();
  Observation obs;
  obs.joint_position_rad = {0.1, -0.2, 0.3, -0.4};
  bus::CdrSample& s = w.sample();
  // A warm-up, not measured (time -1): samples sent while the reader has not yet matched this
  // writer can fall out of the keep-last history before the first repair.
  const long warmup = static_cast<long>(0.2 * b.rate_hz);
  for (long i = -warmup; i < n && !stop_requested().load(); ++i) {
    std::this_thread::sleep_until(next);
    next += period;
    obs.time_s = i < 0 ? -1.0 : monotonic_s();
    s.size =
        static_cast<std::uint32_t>(msg::encode_observation(obs, {s.bytes.data(), s.bytes.size()}));
    w.publish_sample();
  }
  w.writer().wait_for_acknowledgments(2.0);
  return 0;
}

// Starts `stride bench dds --role <role>` with the same timing and bus options.
pid_t spawn_role(const std::string& role, const BenchDdsArgs& b) {
  const std::string exe = std::filesystem::read_symlink("/proc/self/exe").string();
  std::vector<std::string> argv_s = {exe,
                                     "bench",
                                     "dds",
                                     "--role",
                                     role,
                                     "--seconds",
                                     std::to_string(b.seconds),
                                     "--rate",
                                     std::to_string(b.rate_hz)};
  argv_s.insert(argv_s.end(), b.bus_args.begin(), b.bus_args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t child = fork();
  if (child == 0) {
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return child;
}

// The controller's half of the lockstep round trip: answer every observation with a command
// stamped with its time, until none came for a second.
int run_echo(const bus::BusConfig& bc) {
  bus::Participant p(bc, "stride_bench_echo");
  bus::TopicReader obs_r(p, msg::TopicId::kObservation);
  bus::TopicWriter cmd_w(p, msg::TopicId::kJointCommand);
  if (!obs_r.reader().wait_for_match(bc.discovery_timeout_s, 1, &stop_requested()) ||
      !cmd_w.writer().wait_for_match(bc.discovery_timeout_s, 1, &stop_requested())) {
    return 3;
  }
  Observation obs;
  JointCommand cmd;
  bool started = false;
  while (!stop_requested().load()) {
    if (!obs_r.reader().wait(started ? 1.0 : bc.discovery_timeout_s, &stop_requested())) break;
    started = true;
    while (obs_r.take()) {
      if (!msg::decode_observation(obs_r.bytes(), obs)) continue;
      bus::CdrSample& s = cmd_w.sample();
      s.size = static_cast<std::uint32_t>(
          msg::encode_joint_command(cmd, obs.time_s, {s.bytes.data(), s.bytes.size()}));
      cmd_w.publish_sample();
    }
  }
  return 0;
}

struct Stats {
  std::size_t n = 0;
  double mean = 0, p50 = 0, p99 = 0, p999 = 0, max = 0;
};

double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto i = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1) + 0.5);
  return sorted[std::min(i, sorted.size() - 1)];
}

Stats stats(std::vector<double> v) {
  Stats st;
  std::sort(v.begin(), v.end());
  st.n = v.size();
  if (v.empty()) return st;
  for (double x : v) st.mean += x;
  st.mean /= static_cast<double>(v.size());
  st.p50 = percentile(v, 0.5);
  st.p99 = percentile(v, 0.99);
  st.p999 = percentile(v, 0.999);
  st.max = v.back();
  return st;
}

// The sim's half: publish an observation, wait for the command stamped with its time, repeat at
// the rate. The time from write to the decoded answer is what one split-run cycle costs on top
// of physics and control.
bool run_lockstep(const BenchDdsArgs& b, const bus::BusConfig& bc, Stats& out, long& timeouts) {
  bus::Participant p(bc, "stride_bench_robot");
  bus::TopicWriter obs_w(p, msg::TopicId::kObservation);
  bus::TopicReader cmd_r(p, msg::TopicId::kJointCommand);
  const pid_t child = spawn_role("echo", b);
  bool ok = obs_w.writer().wait_for_match(bc.discovery_timeout_s, 1, &stop_requested()) &&
            cmd_r.reader().wait_for_match(bc.discovery_timeout_s, 1, &stop_requested());
  const long n = static_cast<long>(b.seconds * b.rate_hz);
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(n));
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / b.rate_hz));
  auto next = std::chrono::steady_clock::now();
  CycleRecord record;  // the observation as the robot node publishes it
  Observation& obs = record.obs;
  timeouts = 0;
  for (long i = 0; ok && i < n && !stop_requested().load(); ++i) {
    std::this_thread::sleep_until(next);
    next += period;
    obs.time_s = 0.001 * static_cast<double>(i + 1);
    const msg::Stamp want = msg::to_stamp(obs.time_s);
    const double t0 = monotonic_s();
    obs_w.publish(record);
    bool answered = false;
    // The first answer may wait for the echo's own discovery; later ones are one hop back.
    const double limit = i == 0 ? bc.discovery_timeout_s : bc.command_timeout_s;
    while (!answered && monotonic_s() - t0 < limit &&
           cmd_r.reader().wait(limit, &stop_requested())) {
      while (cmd_r.take()) {
        msg::HeaderData h;
        if (msg::decode_joint_command(cmd_r.bytes(), record.cmd, &h) && h.stamp.sec == want.sec &&
            h.stamp.nanosec == want.nanosec) {
          answered = true;
        }
      }
    }
    if (answered) {
      rtt_us.push_back(1e6 * (monotonic_s() - t0));
    } else {
      ++timeouts;
    }
  }
  int status = 0;
  waitpid(child, &status, 0);
  out = stats(std::move(rtt_us));
  return ok && out.n > 0;
}

// One hop: a child sends, this process receives. False if nothing arrived.
bool run_one_hop(const BenchDdsArgs& b, const bus::BusConfig& bc, Stats& out, long& expected_out,
                 std::uint32_t& bytes) {
  bus::Participant p(bc, "stride_bench_receiver");
  // The observation's own QoS, except a deep local queue: a receiver descheduled for more than
  // lockstep_depth periods would otherwise count as loss what is only late.
  bus::Reader& r = p.reader(msg::kTopics[0].name, bus::dds_type(msg::TopicId::kObservation),
                            bus::Qos::kReliable, msg::kMaxMessageBytes, 10000);
  bus::CdrSample sample(msg::kMaxMessageBytes);
  const pid_t child = spawn_role("sender", b);
  const long expected = static_cast<long>(b.seconds * b.rate_hz);
  std::vector<double> lat_us;
  lat_us.reserve(static_cast<std::size_t>(expected));
  Observation obs;
  bool child_done = false;
  int child_status = 0;
  double idle_since = monotonic_s();
  while (static_cast<long>(lat_us.size()) < expected && !stop_requested().load()) {
    if (r.wait(0.1, &stop_requested())) {
      while (r.take(sample)) {
        if (!msg::decode_observation({sample.bytes.data(), sample.size}, obs) || obs.time_s < 0.0) {
          continue;
        }
        lat_us.push_back(1e6 * (monotonic_s() - obs.time_s));
      }
      idle_since = monotonic_s();
    }
    if (!child_done && waitpid(child, &child_status, WNOHANG) == child) child_done = true;
    const double idle = monotonic_s() - idle_since;
    // Before the first sample the sender may still be discovering us; after it, a gap that long
    // means it is done or gone.
    if (child_done && idle > 0.5) break;
    if (lat_us.empty() && idle > bc.discovery_timeout_s + 1.0) break;
  }
  if (!child_done) waitpid(child, &child_status, 0);
  expected_out = expected;
  bytes = sample.size;
  if (lat_us.empty()) {
    std::fprintf(stderr, "stride bench dds: no observation arrived (sender exit status %d)\n",
                 WIFEXITED(child_status) ? WEXITSTATUS(child_status) : -1);
    return false;
  }
  out = stats(std::move(lat_us));
  return true;
}

int run_receiver(const BenchDdsArgs& b, const bus::BusConfig& bc) {
  Stats hop, rtt;
  long expected = 0, timeouts = 0;
  std::uint32_t bytes = 0;
  if (!run_one_hop(b, bc, hop, expected, bytes)) return 3;
  if (!run_lockstep(b, bc, rtt, timeouts)) {
    std::fprintf(stderr, "stride bench dds: the lockstep echo never answered\n");
    return 3;
  }
  const std::string transport(name(bc.transport));
  if (b.json) {
    std::printf(
        "{\"transport\": \"%s\", \"rate_hz\": %.1f, \"sent\": %ld, \"received\": %zu, "
        "\"latency_us\": {\"mean\": %.1f, \"p50\": %.1f, \"p99\": %.1f, \"p999\": %.1f, "
        "\"max\": %.1f}, \"lockstep_round_trip_us\": {\"answered\": %zu, \"timeouts\": %ld, "
        "\"mean\": %.1f, \"p50\": %.1f, \"p99\": %.1f, \"p999\": %.1f, \"max\": %.1f}}\n",
        transport.c_str(), b.rate_hz, expected, hop.n, hop.mean, hop.p50, hop.p99, hop.p999,
        hop.max, rtt.n, timeouts, rtt.mean, rtt.p50, rtt.p99, rtt.p999, rtt.max);
  } else {
    std::printf(
        "dds one-hop latency, /stride/observation (%u bytes, reliable), %s, %.0f Hz for %.1f s\n"
        "  received %zu / %ld\n  p50 %.1f us   p99 %.1f us   p99.9 %.1f us   max %.1f us   "
        "mean %.1f us\n"
        "lockstep round trip (observation -> joint command stamped for it), %.0f Hz for %.1f s\n"
        "  answered %zu, timeouts %ld\n  p50 %.1f us   p99 %.1f us   p99.9 %.1f us   "
        "max %.1f us   mean %.1f us\n",
        bytes, transport.c_str(), b.rate_hz, b.seconds, hop.n, expected, hop.p50, hop.p99, hop.p999,
        hop.max, hop.mean, b.rate_hz, b.seconds, rtt.n, timeouts, rtt.p50, rtt.p99, rtt.p999,
        rtt.max, rtt.mean);
  }
  return 0;
}

}  // namespace

int cmd_bench_dds(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const BenchDdsArgs b = parse_bench_dds_args(args);
  try {
    const bus::BusConfig bc = node_bus_config(b.node);
    install_stop_signals();
    if (b.role == "sender") return run_sender(b, bc);
    if (b.role == "echo") return run_echo(bc);
    return run_receiver(b, bc);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride bench dds: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride bench dds: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
