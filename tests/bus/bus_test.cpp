// Unit tests of src/bus: the bus config (precedence, clear errors), the DDS wrappers on every
// transport, QoS matching and the BusBackend against a fake robot. Each test runs in its own
// network namespace with a private /dev/shm (isolated.sh), so participants see only each other.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "bus/bus_backend.hpp"
#include "bus/bus_config.hpp"
#include "bus/participant.hpp"
#include "bus/topics.hpp"
#include "config/config.hpp"
#include "msg/ros_messages.hpp"
#include "runtime/loop.hpp"

namespace stride::bus {
namespace {

const std::filesystem::path kDefault =
    std::filesystem::path(STRIDE_CONFIG_DIR) / "bus" / "default.yaml";

BusConfig parse(const std::string& yaml, const char* env = nullptr, bool domain_set = false) {
  auto cfg = config::Config::from_string(yaml, "test.yaml");
  BusConfig c = parse_bus_config(cfg.section("bus"), env, domain_set);
  cfg.check_all_used();
  return c;
}

std::string base(const std::string& transport, const std::string& extra = "") {
  return "bus:\n  domain_id: 3\n  transport: " + transport +
         "\n  udp_interfaces: []\n  initial_peers: [127.0.0.1]\n  max_peer_participants: 4\n"
         "  announcement_period_s: 1\n  discovery_timeout_s: 5\n  observation_timeout_s: 1\n  "
         "command_timeout_s: 1\n"
         "  sensor_depth: 5\n  lockstep_depth: 10\n" +
         extra;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(BusConfig, DefaultFileIsLoopbackAndSharedMemoryOnDomain0) {
  const BusConfig c = load_bus_config(kDefault, {{"bus.domain_id", "0"}});
  EXPECT_EQ(c.transport, Transport::kLoopbackShm);
  EXPECT_EQ(c.domain_id, 0);
  ASSERT_EQ(c.initial_peers.size(), 1u);
  EXPECT_EQ(c.initial_peers[0].address, "127.0.0.1");
  EXPECT_EQ(c.initial_peers[0].port, 0);
  EXPECT_TRUE(c.udp_interfaces.empty());
}

TEST(BusConfig, BadTransportNameIsAClearError) {
  const std::string e = error_of([] { parse(base("multicast")); });
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("bus.transport"), std::string::npos) << e;
  EXPECT_NE(e.find("multicast"), std::string::npos) << e;
  EXPECT_NE(e.find("loopback_shm"), std::string::npos) << e;  // lists what is allowed
  const std::string via_set = error_of([] {
    load_bus_config(kDefault, {{"bus.transport", "tcp"}});
  });
  EXPECT_NE(via_set.find("bus.transport"), std::string::npos) << via_set;
}

TEST(BusConfig, UdpNeedsInterfacesAndOnlyUdpTakesThem) {
  EXPECT_NE(error_of([] { parse(base("udp")); }).find("at least one interface"), std::string::npos);
  auto with_if = [](const std::string& t) {
    std::string y = base(t);
    y.replace(y.find("udp_interfaces: []"), 18, "udp_interfaces: [192.168.7.2]");
    return y;
  };
  EXPECT_EQ(parse(with_if("udp")).udp_interfaces.at(0), "192.168.7.2");
  EXPECT_NE(error_of([&] { parse(with_if("loopback")); }).find("only used with transport: udp"),
            std::string::npos);
}

TEST(BusConfig, PeersAreCheckedAddressesWithOptionalPort) {
  auto peers = [](const std::string& list) {
    std::string y = base("loopback");
    y.replace(y.find("initial_peers: [127.0.0.1]"), 26, "initial_peers: " + list);
    return y;
  };
  const BusConfig c = parse(peers("[127.0.0.1, '127.0.0.1:7412']"));
  ASSERT_EQ(c.initial_peers.size(), 2u);
  EXPECT_EQ(c.initial_peers[1].port, 7412);
  EXPECT_NE(error_of([&] { parse(peers("[localhost]")); }).find("not an IPv4 address"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse(peers("['127.0.0.1:99999']")); }).find("port"), std::string::npos);
}

TEST(BusConfig, RosDomainIdWinsOverTheFileButNotOverSet) {
  EXPECT_EQ(parse(base("shm")).domain_id, 3);
  const BusConfig env = parse(base("shm"), "42");
  EXPECT_EQ(env.domain_id, 42);
  EXPECT_EQ(env.domain_source, "ROS_DOMAIN_ID");
  EXPECT_EQ(parse(base("shm"), "42", true).domain_id, 3);
  EXPECT_NE(error_of([] { parse(base("shm"), "abc"); }).find("ROS_DOMAIN_ID"), std::string::npos);
  EXPECT_NE(error_of([] { parse(base("shm"), "233"); }).find("[0, 232]"), std::string::npos);
}

TEST(BusConfig, UnknownKeyIsRejected) {
  EXPECT_NE(error_of([] { parse(base("shm", "  transprt: shm\n")); }).find("transprt"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              load_bus_config(kDefault, {{"bus.domian_id", "1"}});
            }).find("domian"),
            std::string::npos);
}

TEST(BusConfig, TakeBusSetsSplitsTheOverrides) {
  std::vector<std::pair<std::string, std::string>> sets = {{"bus.transport", "shm"},
                                                           {"controller.hlip.z0_m", "0.3"}};
  const auto bus = take_bus_sets(sets);
  ASSERT_EQ(bus.size(), 1u);
  EXPECT_EQ(bus[0].first, "bus.transport");
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].first, "controller.hlip.z0_m");
}

TEST(Topics, NamesAndTypesAreRos2s) {
  EXPECT_EQ(dds_topic_name("/joint_states"), "rt/joint_states");
  EXPECT_EQ(dds_topic_name("stride/observation"), "rt/stride/observation");
  EXPECT_EQ(dds_type(msg::TopicId::kJointStates), "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(dds_type(msg::TopicId::kImu), "sensor_msgs::msg::dds_::Imu_");
  EXPECT_EQ(dds_type(msg::TopicId::kPushForce), "geometry_msgs::msg::dds_::WrenchStamped_");
  EXPECT_EQ(dds_type(msg::TopicId::kJointCommand), "stride_msgs::msg::dds_::JointCommand_");
  EXPECT_EQ(default_qos(msg::TopicId::kObservation), Qos::kReliable);
  EXPECT_EQ(default_qos(msg::TopicId::kJointCommand), Qos::kReliable);
  EXPECT_EQ(default_qos(msg::TopicId::kJointStates), Qos::kSensorData);
  EXPECT_EQ(default_qos(msg::TopicId::kImu), Qos::kSensorData);
}

BusConfig test_config(Transport t) {
  BusConfig c = load_bus_config(kDefault, {{"bus.domain_id", "7"}});
  c.transport = t;
  // The "real network" transport, exercised on the loopback address (the tests have no other).
  if (t == Transport::kUdp) c.udp_interfaces = {"127.0.0.1"};
  c.discovery_timeout_s = 10.0;
  return c;
}

class Transports : public ::testing::TestWithParam<Transport> {};

TEST_P(Transports, JointStatesArriveByteForByte) {
  const BusConfig c = test_config(GetParam());
  Participant a(c, "test_writer"), b(c, "test_reader");
  TopicWriter w(a, msg::TopicId::kJointStates);
  TopicReader r(b, msg::TopicId::kJointStates);
  ASSERT_TRUE(w.writer().wait_for_match(10.0));
  ASSERT_TRUE(r.reader().wait_for_match(10.0));
  CycleRecord rec;
  rec.has_diag = true;
  Observation& obs = rec.obs;
  Diagnostics& diag = rec.diag;
  int received = 0;
  for (int i = 0; i < 20 && received == 0; ++i) {
    obs.time_s = 0.001 * i;
    obs.joint_position_rad = {0.1 * i, -0.2, 0.3, -0.4};
    diag.torque_Nm = {1.0, 2.0, 3.0, 4.0 + i};
    ASSERT_TRUE(w.publish(rec));
    // Best effort: a sample may be lost, so wait a bounded time for any of them.
    if (r.reader().wait(0.5) && r.take()) {
      ++received;
      ASSERT_EQ(r.sample().size, w.sample().size);
      EXPECT_EQ(0, std::memcmp(r.sample().bytes.data(), w.sample().bytes.data(), w.sample().size));
      msg::JointStateData js;
      ASSERT_TRUE(msg::decode_joint_state(r.bytes(), js));
      EXPECT_EQ(js.name_count, 4);
      EXPECT_EQ(js.name[1], "right_knee");
      EXPECT_DOUBLE_EQ(js.position[0], 0.1 * i);
      EXPECT_DOUBLE_EQ(js.effort[3], 4.0 + i);
    }
  }
  EXPECT_EQ(received, 1);
}

INSTANTIATE_TEST_SUITE_P(Bus, Transports,
                         ::testing::Values(Transport::kLoopbackShm, Transport::kLoopback,
                                           Transport::kShm, Transport::kUdp),
                         [](const auto& info) { return std::string(name(info.param)); });

TEST(Participant, LoopbackPeerReachesSharedMemoryAndLoopbackDefault) {
  // A loopback-only participant (what ROS_LOCALHOST_ONLY=1 gives) and the default one match.
  Participant a(test_config(Transport::kLoopback), "ros_localhost_only");
  Participant b(test_config(Transport::kLoopbackShm), "stride_default");
  Writer& w = b.writer("/probe", "stride_msgs::msg::dds_::Observation_", Qos::kReliable, 512);
  Reader& r = a.reader("/probe", "stride_msgs::msg::dds_::Observation_", Qos::kSensorData, 512);
  EXPECT_TRUE(w.wait_for_match(10.0));
  EXPECT_TRUE(r.wait_for_match(10.0));
}

TEST(Participant, ReliableReaderDoesNotMatchBestEffortWriterAndTimesOut) {
  const BusConfig c = test_config(Transport::kLoopbackShm);
  Participant a(c, "a"), b(c, "b");
  Writer& w = a.writer("/qos", "stride_msgs::msg::dds_::Observation_", Qos::kSensorData, 512);
  Reader& r = b.reader("/qos", "stride_msgs::msg::dds_::Observation_", Qos::kReliable, 512);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(r.wait_for_match(0.5));
  EXPECT_FALSE(w.wait_for_match(0.1));
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited, 0.55);
  EXPECT_LT(waited, 3.0);
}

TEST(Participant, DifferentDomainsDoNotMatch) {
  BusConfig other = test_config(Transport::kLoopbackShm);
  other.domain_id = 8;
  Participant a(test_config(Transport::kLoopbackShm), "domain7"), b(other, "domain8");
  Writer& w = a.writer("/d", "stride_msgs::msg::dds_::Observation_", Qos::kReliable, 512);
  Reader& r = b.reader("/d", "stride_msgs::msg::dds_::Observation_", Qos::kReliable, 512);
  EXPECT_FALSE(w.wait_for_match(1.5));
  EXPECT_EQ(r.matched(), 0);
}

TEST(Participant, SameTopicWithAnotherTypeIsAnError) {
  Participant a(test_config(Transport::kShm), "a");
  a.writer("/x", "stride_msgs::msg::dds_::Observation_", Qos::kReliable, 512);
  EXPECT_THROW(a.reader("/x", "sensor_msgs::msg::dds_::Imu_", Qos::kReliable, 512), BusError);
}

JointCommand Damping(double kd) {
  JointCommand c;
  c.mode = JointMode::kDamping;
  c.kd_Nms_per_rad.fill(kd);
  return c;
}

TEST(BusBackend, ASilentRobotIsAStopRequestWithAClearMessage) {
  BusConfig c = test_config(Transport::kLoopbackShm);
  c.discovery_timeout_s = 0.3;
  Participant p(c, "lonely_controller");
  BusBackend backend(p, Damping(1.0));
  EXPECT_EQ(backend.connect(), BusWait::kTimeout);
  EXPECT_TRUE(backend.stop_requested());
  EXPECT_NE(backend.message().find("rt/stride/observation"), std::string::npos)
      << backend.message();
  EXPECT_NE(backend.message().find("discovery_timeout_s"), std::string::npos) << backend.message();
  Participant q(c, "another_controller");
  BusBackend reading(q, Damping(1.0));
  const Observation o = reading.read();  // nobody publishes: times out, no exception
  EXPECT_FALSE(o.link_ok);
  EXPECT_EQ(reading.status(), BusWait::kTimeout);
  EXPECT_NE(reading.message().find("no observation"), std::string::npos) << reading.message();
  std::atomic<bool> cancel{true};
  BusBackend cancelled(p, Damping(1.0), &cancel);
  cancelled.read();
  EXPECT_EQ(cancelled.status(), BusWait::kCancelled);
}

TEST(BusBackend, LockstepWithAFakeRobot) {
  const BusConfig c = test_config(Transport::kLoopbackShm);
  Participant robot(c, "fake_robot"), ctl(c, "controller");
  TopicWriter obs_w(robot, msg::TopicId::kObservation);
  TopicReader cmd_r(robot, msg::TopicId::kJointCommand);
  BusBackend backend(ctl, Damping(2.5));
  ASSERT_TRUE(obs_w.writer().wait_for_match(10.0));
  ASSERT_TRUE(cmd_r.reader().wait_for_match(10.0));
  ASSERT_EQ(backend.connect(), BusWait::kOk);
  CycleRecord rec;
  for (int k = 0; k < 50; ++k) {
    Observation& obs = rec.obs;
    obs.time_s = 0.001 * (k + 1);
    obs.joint_velocity_radps = {0.0, 0.0, 0.0, 1.0 * k};
    obs.contact_left = k % 2 == 0;
    ASSERT_TRUE(obs_w.publish(rec));
    const Observation got = backend.read();
    EXPECT_EQ(got.time_s, obs.time_s);
    EXPECT_EQ(got.joint_velocity_radps[3], 1.0 * k);
    EXPECT_EQ(got.contact_left, obs.contact_left);
    JointCommand cmd;
    cmd.mode = JointMode::kActive;
    cmd.q_des_rad = {0.5, 0.0, 0.0, -0.5 * k};
    backend.write(cmd);
    ASSERT_TRUE(cmd_r.reader().wait(5.0));
    ASSERT_TRUE(cmd_r.take());
    JointCommand back;
    msg::HeaderData h;
    ASSERT_TRUE(msg::decode_joint_command(cmd_r.bytes(), back, &h));
    EXPECT_EQ(h.stamp.sec, msg::to_stamp(obs.time_s).sec);
    EXPECT_EQ(h.stamp.nanosec, msg::to_stamp(obs.time_s).nanosec);  // answers this observation
    EXPECT_EQ(back.q_des_rad[3], -0.5 * k);
  }
  EXPECT_EQ(backend.observations(), 50);
  backend.stop();
  ASSERT_TRUE(cmd_r.reader().wait(5.0));
  ASSERT_TRUE(cmd_r.take());
  JointCommand damping;
  ASSERT_TRUE(msg::decode_joint_command(cmd_r.bytes(), damping));
  EXPECT_EQ(damping.mode, JointMode::kDamping);
  EXPECT_EQ(damping.kd_Nms_per_rad[2], 2.5);
}

// The two halves of a split run, each in the one loop: a fake robot driven through a
// RemoteController, a fake controller driven through a BusBackend. The robot side sees the
// controller's commands, state and telemetry of every cycle, and both end on the same cycle.
class Clockwork final : public Backend {
 public:
  Observation read() override {
    Observation o;
    o.time_s = 1e-3 * static_cast<double>(writes);
    o.joint_position_rad[0] = 0.01 * static_cast<double>(writes);
    return o;
  }
  void write(const JointCommand& c) override {
    ++writes;
    last = c;
  }
  void stop() noexcept override { ++stops; }
  long writes = 0;
  int stops = 0;
  JointCommand last;
};

class Echo final : public Controller {
 public:
  void reset(const Observation&) override {}
  JointCommand update(const Observation& obs) override {
    values_[0] = obs.joint_position_rad[0];
    values_[1] = -obs.time_s;
    ++state_.steps;
    JointCommand c;
    c.mode = JointMode::kActive;
    c.q_des_rad[1] = 2.0 * obs.joint_position_rad[0];
    return c;
  }
  void request_stop() override {}
  const ControllerState& state() const override { return state_; }
  std::span<const std::string_view> telemetry_names() const override { return names_; }
  std::span<const double> telemetry() const override { return values_; }

 private:
  ControllerState state_;
  std::array<std::string_view, 2> names_ = {"echo_q_rad", "minus_t_s"};
  std::array<double, 2> values_{};
};

class Keep final : public CycleSink {
 public:
  void write(const CycleRecord& r) override { records.push_back(r); }
  std::vector<CycleRecord> records;
};

TEST(SplitRun, RemoteControllerAndBusBackendRunTheSameCycles) {
  const BusConfig c = test_config(Transport::kLoopbackShm);
  Echo echo;
  Participant robot_p(c, "robot_node"), ctl_p(c, "controller_node");
  RemoteController remote(robot_p, echo.telemetry_names(), 10.0, 5.0, Damping(1.0));
  BusBackend bus(ctl_p, Damping(1.0));
  BusPublisher answers(ctl_p,
                       std::array{msg::TopicId::kWalkingState, msg::TopicId::kControllerTelemetry});
  runtime::LoopOptions o;
  o.duration_s = 0.05;
  runtime::LoopResult controller_side;
  std::thread controller_node([&] {
    std::array<Writer*, 2> extra = {&answers.writers()[0].writer(), &answers.writers()[1].writer()};
    ASSERT_EQ(bus.connect(extra), BusWait::kOk);
    const StopSource* stops[] = {&bus};
    CycleSink* sinks[] = {&answers};
    runtime::LoopOptions co = o;
    co.stop_sources = stops;
    controller_side = runtime::run_lockstep(bus, echo, co, sinks);
  });
  ASSERT_EQ(remote.connect(10.0), BusWait::kOk);
  Clockwork robot;
  Keep keep;
  CycleSink* sinks[] = {&keep};
  const StopSource* stops[] = {&remote};
  runtime::LoopOptions ro = o;
  ro.stop_sources = stops;
  const runtime::LoopResult robot_side = runtime::run_lockstep(robot, remote, ro, sinks);
  remote.finish(robot_side.last, 5.0);
  controller_node.join();
  EXPECT_EQ(remote.status(), BusWait::kOk) << remote.message();
  EXPECT_EQ(robot_side.end, runtime::LoopEnd::kDuration);
  EXPECT_EQ(robot_side.cycles, 50);
  EXPECT_EQ(controller_side.cycles, 50);
  EXPECT_EQ(controller_side.end, runtime::LoopEnd::kDuration);
  ASSERT_EQ(keep.records.size(), 50u);
  for (std::size_t k = 0; k < keep.records.size(); ++k) {
    const CycleRecord& r = keep.records[k];
    ASSERT_EQ(r.controller_count, 2);
    EXPECT_EQ(r.controller_values()[0], r.obs.joint_position_rad[0]) << "cycle " << k;
    EXPECT_EQ(r.controller_values()[1], -r.obs.time_s);
    EXPECT_EQ(r.cmd.q_des_rad[1], 2.0 * r.obs.joint_position_rad[0]);
    EXPECT_EQ(r.state.steps, static_cast<int>(k) + 1) << "the state of this very cycle";
  }
  EXPECT_EQ(robot.stops, 1);
}

TEST(SplitRun, AControllerThatStopsAnsweringStopsTheRobotInTheSafeState) {
  BusConfig c = test_config(Transport::kLoopbackShm);
  Echo echo;
  Participant robot_p(c, "robot_node"), ctl_p(c, "mute_controller");
  RemoteController remote(robot_p, echo.telemetry_names(), 0.5, 0.2, Damping(3.0));
  // Readers and writers that match but never answer.
  TopicReader obs_r(ctl_p, msg::TopicId::kObservation);
  TopicWriter cmd_w(ctl_p, msg::TopicId::kJointCommand);
  TopicWriter state_w(ctl_p, msg::TopicId::kWalkingState);
  TopicWriter tel_w(ctl_p, msg::TopicId::kControllerTelemetry);
  ASSERT_EQ(remote.connect(10.0), BusWait::kOk);
  Clockwork robot;
  const StopSource* stops[] = {&remote};
  runtime::LoopOptions o;
  o.duration_s = 10.0;
  o.stop_sources = stops;
  const runtime::LoopResult r = runtime::run_lockstep(robot, remote, o);
  EXPECT_EQ(r.end, runtime::LoopEnd::kStopRequested);
  EXPECT_EQ(remote.status(), BusWait::kTimeout);
  EXPECT_NE(remote.message().find("first joint command"), std::string::npos) << remote.message();
  EXPECT_EQ(robot.last.mode, JointMode::kDamping)
      << "the cycle without an answer got the safe command";
  EXPECT_EQ(robot.last.kd_Nms_per_rad[0], 3.0);
  EXPECT_EQ(robot.stops, 1);
}

}  // namespace
}  // namespace stride::bus
