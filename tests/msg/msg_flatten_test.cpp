// The schema-driven decoder of `stride log export-csv`, fed stride's own encodings: every type's
// schema text (generated from msg/) decodes the encoder's bytes field for field, last field
// included, which also cross-checks schema text against encoder order and alignment.
#include "msg/msg_flatten.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "msg/ros_messages.hpp"

namespace stride::msg {
namespace {

struct Flat {
  std::vector<std::string> names, values;
  std::string at(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return values[i];
    }
    ADD_FAILURE() << "no column " << name;
    return "";
  }
};

Flat flatten(MessageType type, std::span<const std::uint8_t> bytes) {
  const MessageTypeInfo& info = message_type(type);
  MessageFlattener f(info.ros_name, info.schema);
  Flat out;
  EXPECT_TRUE(f.flatten(bytes, out.names, out.values)) << info.ros_name;
  return out;
}

TEST(MessageFlattener, DecodesEveryStrideMessageFromItsSchema) {
  Observation obs;
  obs.time_s = 2.5;
  obs.joint_position_rad = {0.1, 0.2, 0.3, 0.4};
  obs.pelvis_accel_mps2 = {1, 2, 9.75};
  obs.contact_left = true;
  obs.link_ok = false;
  obs.bus_voltage_V = 11.25;
  JointCommand cmd;
  cmd.mode = JointMode::kDamping;
  cmd.tau_ff_Nm = {0, 0, 0, -1.5};
  ControllerState st;
  st.walk_state = WalkState::kStopped;
  st.last_step_length_m = 0.07;
  st.fault_flags = 9;
  Diagnostics d;
  d.foot_force_N = {3, 4};
  d.push_request_N = {5, 6};
  d.collapsed = true;
  d.push_force_N = {2.5, -1};
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  auto bytes = [&](std::size_t n) { return std::span<const std::uint8_t>(buf.data(), n); };

  Flat o = flatten(MessageType::kObservation, bytes(encode_observation(obs, buf)));
  EXPECT_EQ(o.names.size(), 21u);
  EXPECT_EQ(o.at("header_stamp_s"), "2.500000000");
  EXPECT_EQ(o.at("time_s"), "2.5");
  EXPECT_EQ(o.at("joint_position_left_hip_rad"), "0.3");
  EXPECT_EQ(o.at("pelvis_accel_z_mps2"), "9.75");
  EXPECT_EQ(o.at("contact_left"), "1");
  EXPECT_EQ(o.at("bus_voltage_V"), "11.25");
  EXPECT_EQ(o.names.back(), "link_ok");
  EXPECT_EQ(o.values.back(), "0");

  Flat c = flatten(MessageType::kJointCommand, bytes(encode_joint_command(cmd, 1.0, buf)));
  EXPECT_EQ(c.at("mode"), "1");
  EXPECT_EQ(c.at("effort_left_knee_Nm"), "-1.5");
  EXPECT_EQ(c.names.back(), "effort_left_knee_Nm");

  Flat js = flatten(MessageType::kJointState, bytes(encode_joint_states(obs, &d, buf)));
  EXPECT_EQ(js.at("position_left_knee_rad"), "0.4");
  EXPECT_EQ(js.names.size(), 2u + 12u);  // names label the sequences, not columns of their own

  Flat imu = flatten(MessageType::kImu, bytes(encode_imu(obs, buf)));
  EXPECT_EQ(imu.at("header_frame_id"), "pelvis");
  EXPECT_EQ(imu.at("linear_acceleration_z_mps2"), "9.75");
  EXPECT_EQ(imu.names.back(), "linear_acceleration_covariance_8");

  Flat cs = flatten(MessageType::kContactState, bytes(encode_contacts(obs, buf)));
  EXPECT_EQ(cs.at("left"), "1");

  Flat ws = flatten(MessageType::kWalkingState, bytes(encode_walking_state(st, 0.0, buf)));
  EXPECT_EQ(ws.at("walk_state"), "3");
  EXPECT_EQ(ws.at("last_step_length_m"), "0.07");
  EXPECT_EQ(ws.at("phase_time_s"), "0");
  EXPECT_EQ(ws.names.back(), "fault_flags");
  EXPECT_EQ(ws.values.back(), "9");

  Flat tr = flatten(MessageType::kSimTruth, bytes(encode_sim_truth(d, 0.0, buf)));
  EXPECT_EQ(tr.at("foot_force_left_N"), "4");  // labels from the comment "(right, left)"
  EXPECT_EQ(tr.at("push_request_z_N"), "6");
  EXPECT_EQ(tr.names.back(), "collapsed");
  EXPECT_EQ(tr.values.back(), "1");

  Flat w = flatten(MessageType::kWrenchStamped, bytes(encode_push_force(d, 0.0, buf)));
  EXPECT_EQ(w.at("wrench_force_x_N"), "2.5");
  EXPECT_EQ(w.at("wrench_force_z_N"), "-1");
  EXPECT_EQ(w.names.back(), "wrench_torque_z_Nm");
}

TEST(MessageFlattener, RejectsShortMessagesAndBrokenSchemas) {
  Observation obs;
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  const std::size_t n = encode_observation(obs, buf);
  const MessageTypeInfo& info = message_type(MessageType::kObservation);
  MessageFlattener f(info.ros_name, info.schema);
  std::vector<std::string> names, values;
  EXPECT_FALSE(f.flatten(std::span<const std::uint8_t>(buf.data(), n - 1), names, values));
  EXPECT_THROW(MessageFlattener("a/msg/B", "pkg/Missing m\n"), std::runtime_error);
  EXPECT_THROW(MessageFlattener("a/msg/B", "float64\n"), std::runtime_error);
}

}  // namespace
}  // namespace stride::msg
