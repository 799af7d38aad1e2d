// An independent ROS 2-style subscriber of /joint_states: only the public ROS 2 definition of
// sensor_msgs/msg/JointState (idl/JointState.idl, compiled by fastddsgen -typeros2) and Fast-DDS.
// No stride header or library is used, so it sees stride exactly as a ROS 2 node would.
//
//   jointstate_listener receive <out.csv> <min_messages> <timeout_s>
//       subscribes to rt/joint_states (UDP on 127.0.0.1 only, like ROS_LOCALHOST_ONLY=1)
//       and writes one row per message; exits 0 once min_messages arrived and the topic went
//       quiet for 1 s, 1 on timeout.
//   jointstate_listener compare <received.csv> <cycles.csv>
//       checks every received message against stride's per-cycle CSV of the same run: joint
//       names and order, position, velocity and effort at the row with the message's stamp.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "JointStatePubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

int receive(const std::string& out_path, long min_messages, double timeout_s) {
  fdds::DomainParticipantQos qos;
  qos.name("independent_jointstate_listener");
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  qos.transport().user_transports.push_back(udp);
  // As rmw_fastrtps does with ROS_LOCALHOST_ONLY=1: UDP on loopback only, no initial peers (its
  // own announcements go to the default multicast 239.255.0.1:7400; stride's unicast
  // announcements to the loopback participant ports reach it). With STRIDE_TEST_PEERS=1 it also
  // announces itself by unicast to the first participant ports of domain 0 (7410 + 2 * id).
  const char* peers = std::getenv("STRIDE_TEST_PEERS");
  const int n_peers = peers != nullptr && std::string(peers) == "1" ? 10 : 0;
  for (int id = 0; id < n_peers; ++id) {
    Locator_t loc;
    IPLocator::setIPv4(loc, 127, 0, 0, 1);
    loc.port = static_cast<std::uint32_t>(7410 + 2 * id);
    qos.wire_protocol().builtin.initialPeersList.push_back(loc);
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(0, qos);
  if (p == nullptr) return 2;
  fdds::TypeSupport type(new sensor_msgs::msg::JointStatePubSubType());
  type.register_type(p);
  fdds::Topic* topic =
      p->create_topic("rt/joint_states", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;  // ROS 2 sensor-data profile
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 100;
  fdds::DataReader* reader = sub->create_datareader(topic, rq);
  if (type.get_type_name() != "sensor_msgs::msg::dds_::JointState_" || reader == nullptr) {
    std::fprintf(stderr, "listener: unexpected type name %s\n", type.get_type_name().c_str());
    return 2;
  }
  std::ofstream out(out_path);
  long n = 0;
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  sensor_msgs::msg::JointState msg;
  fdds::SampleInfo info;
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    if (n >= min_messages && now - last > std::chrono::seconds(1)) break;
    if (now - start > std::chrono::duration<double>(timeout_s)) break;
    if (!reader->wait_for_unread_message({0, 100000000})) continue;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++n;
      last = std::chrono::steady_clock::now();
      out << msg.header().stamp().sec() << ',' << msg.header().stamp().nanosec() << ','
          << msg.header().frame_id();
      out << ',' << msg.name().size();
      for (const auto& s : msg.name()) out << ',' << s;
      out.precision(17);
      for (const auto* v : {&msg.position(), &msg.velocity(), &msg.effort()}) {
        out << ',' << v->size();
        for (double d : *v) out << ',' << d;
      }
      out << '\n';
    }
  }
  p->delete_contained_entities();
  factory->delete_participant(p);
  std::printf("listener: %ld JointState messages on rt/joint_states\n", n);
  return n >= min_messages ? 0 : 1;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string s;
  while (std::getline(ss, s, ',')) f.push_back(s);
  return f;
}

int compare(const std::string& received, const std::string& cycles) {
  std::ifstream c(cycles);
  std::string line;
  if (!std::getline(c, line)) {
    std::fprintf(stderr, "compare: %s is empty\n", cycles.c_str());
    return 1;
  }
  const std::vector<std::string> header = split(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  const std::vector<std::string> joints = {"right_hip", "right_knee", "left_hip", "left_knee"};
  for (const auto& j : joints) {
    for (const std::string& k : {"q_" + j + "_rad", "qd_" + j + "_radps", "torque_" + j + "_Nm"}) {
      if (!col.count(k)) {
        std::fprintf(stderr, "compare: column %s missing in %s\n", k.c_str(), cycles.c_str());
        return 1;
      }
    }
  }
  // Rows by time in microseconds (the control period is 1 ms: unique keys).
  std::map<long long, std::vector<double>> rows;
  while (std::getline(c, line)) {
    const auto f = split(line);
    std::vector<double> v;
    for (const auto& s : f) v.push_back(std::strtod(s.c_str(), nullptr));
    rows[std::llround(v[0] * 1e6)] = v;
  }
  std::ifstream r(received);
  long checked = 0, bad = 0;
  while (std::getline(r, line)) {
    const auto f = split(line);
    std::size_t i = 0;
    const long long sec = std::stoll(f[i++]);
    const long long nsec = std::stoll(f[i++]);
    const std::string frame = f[i++];
    const double t = static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
    const auto it = rows.find(std::llround(t * 1e6));
    auto fail = [&](const std::string& what) {
      if (bad++ < 5) std::fprintf(stderr, "compare: t = %.6f: %s\n", t, what.c_str());
    };
    if (it == rows.end()) {
      fail("no cycle with this stamp");
      continue;
    }
    const std::size_t n_names = std::stoul(f[i++]);
    if (n_names != joints.size()) fail("expected 4 names");
    for (std::size_t k = 0; k < n_names && k < joints.size(); ++k) {
      if (f[i + k] != joints[k]) fail("name " + std::to_string(k) + " is " + f[i + k]);
    }
    i += n_names;
    const char* prefixes[3][2] = {{"q_", "_rad"}, {"qd_", "_radps"}, {"torque_", "_Nm"}};
    for (const auto& pf : prefixes) {
      const std::size_t n = std::stoul(f[i++]);
      if (n != joints.size()) fail(std::string(pf[0]) + ": expected 4 values");
      for (std::size_t k = 0; k < n && k < joints.size(); ++k) {
        const double got = std::strtod(f[i + k].c_str(), nullptr);
        const double want = it->second[col[pf[0] + joints[k] + pf[1]]];
        // The CSV prints 9 significant digits; the message carries the exact double.
        if (!(std::fabs(got - want) <= 1e-8 * std::max(1.0, std::fabs(want)))) {
          fail(std::string(pf[0]) + joints[k] + " = " + std::to_string(got) + ", CSV says " +
               std::to_string(want));
        }
      }
      i += n;
    }
    ++checked;
  }
  std::printf("compare: %ld messages checked against %zu cycles, %ld mismatches\n", checked,
              rows.size(), bad);
  return checked > 0 && bad == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "receive" && argc == 5)
    return receive(argv[2], std::atol(argv[3]), std::atof(argv[4]));
  if (mode == "compare" && argc == 4) return compare(argv[2], argv[3]);
  std::fprintf(stderr,
               "usage: jointstate_listener receive <out.csv> <min> <timeout_s> | compare "
               "<received.csv> <cycles.csv>\n");
  return 2;
}
