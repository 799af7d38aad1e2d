// CDR layouts of stride's messages against byte offsets computed by hand from the XCDR1 rules
// (alignment counted from the byte after the 4-byte encapsulation header), round trips, and the
// generated ros2msg schema text.
#include "msg/ros_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "msg/cdr.hpp"
#include "msg/msg_flatten.hpp"

namespace stride::msg {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Reads a little-endian value at `offset` counted from the byte after the encapsulation header.
template <typename T>
T at(const Bytes& b, std::size_t offset) {
  T v{};
  std::memcpy(&v, b.data() + kCdrHeaderBytes + offset, sizeof(T));
  return v;
}

Bytes encoded(std::size_t n, const std::array<std::uint8_t, kMaxMessageBytes>& buf) {
  return Bytes(buf.begin(), buf.begin() + n);
}

TEST(Cdr, WriterAlignsRelativeToTheEncapsulationHeader) {
  std::array<std::uint8_t, 64> buf{};
  buf.fill(0xAA);
  CdrWriter w(buf);
  w.u8(7);         // offset 0
  w.i32(-2);       // aligned to 4: pad 1..3, value 4..7
  w.u8(1);         // 8
  w.f64(0.25);     // aligned to 8: pad 9..15, value 16..23
  w.string("ab");  // length 24..27 = 3, bytes 28..30
  w.count(1);      // aligned to 4: pad 31, 32..35
  ASSERT_TRUE(w.ok());
  ASSERT_EQ(w.size(), 4u + 36u);
  const Bytes b(buf.begin(), buf.begin() + w.size());
  EXPECT_EQ((Bytes{b[0], b[1], b[2], b[3]}), (Bytes{0x00, 0x01, 0x00, 0x00}));
  EXPECT_EQ(at<std::uint8_t>(b, 0), 7);
  for (int i = 1; i < 4; ++i) EXPECT_EQ(at<std::uint8_t>(b, i), 0) << i;
  EXPECT_EQ(at<std::int32_t>(b, 4), -2);
  for (int i = 9; i < 16; ++i) EXPECT_EQ(at<std::uint8_t>(b, i), 0) << i;
  EXPECT_EQ(at<double>(b, 16), 0.25);
  EXPECT_EQ(at<std::uint32_t>(b, 24), 3u);
  EXPECT_EQ(at<char>(b, 28), 'a');
  EXPECT_EQ(at<char>(b, 29), 'b');
  EXPECT_EQ(at<char>(b, 30), '\0');
  EXPECT_EQ(at<std::uint8_t>(b, 31), 0);
  EXPECT_EQ(at<std::uint32_t>(b, 32), 1u);
  EXPECT_EQ(buf[40], 0xAA);  // nothing past the end

  CdrReader r(b);
  EXPECT_EQ(r.u8(), 7);
  EXPECT_EQ(r.i32(), -2);
  EXPECT_EQ(r.u8(), 1);
  EXPECT_EQ(r.f64(), 0.25);
  EXPECT_EQ(r.string(), "ab");
  EXPECT_EQ(r.count(4), 1u);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(Cdr, WriterStopsAtTheEndOfTheBuffer) {
  std::array<std::uint8_t, 16> buf{};
  buf.fill(0xAA);
  CdrWriter w{std::span<std::uint8_t>(buf).first(10)};
  w.u32(1);
  w.f64(2.0);  // would need bytes 8..15 after the header
  EXPECT_FALSE(w.ok());
  EXPECT_EQ(w.size(), 0u);
  for (std::size_t i = 10; i < buf.size(); ++i) EXPECT_EQ(buf[i], 0xAA);
}

TEST(Cdr, ReaderRejectsBadInput) {
  const Bytes big_endian = {0x00, 0x00, 0x00, 0x00, 0, 0, 0, 1};
  CdrReader r1(big_endian);
  r1.u32();
  EXPECT_FALSE(r1.ok());
  // String without its NUL.
  const Bytes no_nul = {0x00, 0x01, 0x00, 0x00, 2, 0, 0, 0, 'a', 'b'};
  CdrReader r2(no_nul);
  r2.string();
  EXPECT_FALSE(r2.ok());
  // Sequence longer than the caller's capacity.
  const Bytes long_seq = {0x00, 0x01, 0x00, 0x00, 5, 0, 0, 0};
  CdrReader r3(long_seq);
  std::array<double, 4> out{};
  EXPECT_EQ(r3.f64_sequence(out), 0u);
  EXPECT_FALSE(r3.ok());
}

TEST(Stamp, SplitsSecondsAndRoundsNanoseconds) {
  EXPECT_EQ(to_stamp(1.5).sec, 1);
  EXPECT_EQ(to_stamp(1.5).nanosec, 500000000u);
  EXPECT_EQ(to_stamp(0.001).nanosec, 1000000u);
  const Stamp s = to_stamp(2.9999999999);  // rounds up to the next second
  EXPECT_EQ(s.sec, 3);
  EXPECT_EQ(s.nanosec, 0u);
  const Stamp neg = to_stamp(-1.7);  // ROS: -1.7 s is {sec -2, nanosec 3e8}
  EXPECT_EQ(neg.sec, -2);
  EXPECT_EQ(neg.nanosec, 300000000u);
  EXPECT_NEAR(to_seconds(to_stamp(12.3456789)), 12.3456789, 1e-9);
}

TEST(Messages, ContactStateBytes) {
  Observation obs;
  obs.time_s = 1.5;
  obs.contact_right = true;
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  const Bytes b = encoded(encode_contacts(obs, buf), buf);
  const Bytes expected = {0x00, 0x01, 0x00, 0x00,  // encapsulation: plain CDR, little-endian
                          0x01, 0x00, 0x00, 0x00,  // stamp.sec = 1
                          0x00, 0x65, 0xCD, 0x1D,  // stamp.nanosec = 500000000
                          0x01, 0x00, 0x00, 0x00,  // frame_id length 1 (just the NUL)
                          0x00,                    // NUL
                          0x01, 0x00};             // right, left
  EXPECT_EQ(b, expected);
  ContactData d;
  ASSERT_TRUE(decode_contacts(b, d));
  EXPECT_TRUE(d.right);
  EXPECT_FALSE(d.left);
  EXPECT_EQ(d.header.frame_id, "");
  EXPECT_EQ(d.header.stamp.nanosec, 500000000u);
}

TEST(Messages, JointCommandLayout) {
  JointCommand cmd;
  cmd.mode = JointMode::kActive;
  for (int j = 0; j < kNumJoints; ++j) {
    cmd.q_des_rad[j] = 0.1 * j;
    cmd.qd_des_radps[j] = 1.0 + j;
    cmd.kp_Nm_per_rad[j] = 10.0 + j;
    cmd.kd_Nms_per_rad[j] = 0.5 + j;
    cmd.tau_ff_Nm[j] = -0.25 * j;
  }
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  buf.fill(0xAA);
  const Bytes b = encoded(encode_joint_command(cmd, 2.0, buf), buf);
  // header 0..12, mode 13, pad 14..15, five float64[4] from 16: 16 + 160 = 176.
  ASSERT_EQ(b.size(), 4u + 176u);
  EXPECT_EQ(at<std::uint8_t>(b, 13), 2);
  EXPECT_EQ(at<std::uint8_t>(b, 14), 0);
  EXPECT_EQ(at<std::uint8_t>(b, 15), 0);
  EXPECT_EQ(at<double>(b, 16 + 8 * 3), 0.1 * 3);  // q_des[3]
  EXPECT_EQ(at<double>(b, 48), 1.0);              // qd_des[0]
  EXPECT_EQ(at<double>(b, 80 + 8), 11.0);         // kp[1]
  EXPECT_EQ(at<double>(b, 112 + 16), 2.5);        // kd[2]
  EXPECT_EQ(at<double>(b, 144 + 24), -0.75);      // tau_ff[3]
  JointCommand back;
  HeaderData h;
  ASSERT_TRUE(decode_joint_command(b, back, &h));
  EXPECT_EQ(h.stamp.sec, 2);
  EXPECT_EQ(back.mode, JointMode::kActive);
  EXPECT_EQ(back.kd_Nms_per_rad, cmd.kd_Nms_per_rad);
  EXPECT_EQ(back.tau_ff_Nm, cmd.tau_ff_Nm);
  // Every shorter buffer fails cleanly.
  for (std::size_t n = 0; n < b.size(); ++n) {
    EXPECT_FALSE(decode_joint_command(std::span(b).first(n), back)) << n;
    std::array<std::uint8_t, kMaxMessageBytes> small{};
    EXPECT_EQ(encode_joint_command(cmd, 2.0, std::span(small).first(n)), 0u) << n;
  }
}

TEST(Messages, JointStateLayoutWithStringsAndSequences) {
  JointCommand cmd;
  cmd.q_des_rad = {0.1, 0.2, 0.3, 0.4};
  cmd.qd_des_radps = {1, 2, 3, 4};
  cmd.tau_ff_Nm = {-1, -2, -3, -4};
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  const Bytes b = encoded(encode_joint_targets(cmd, 0.25, buf), buf);
  // header 0..12; names count at 16; "right_hip" len 20, text 24..33; "right_knee" len 36,
  // text 40..50; "left_hip" len 52, text 56..64; "left_knee" len 68, text 72..81;
  // position count 84, doubles 88..119; velocity count 120, doubles 128..159; effort count 160,
  // doubles 168..199.
  ASSERT_EQ(b.size(), 4u + 200u);
  EXPECT_EQ(at<std::uint32_t>(b, 16), 4u);
  EXPECT_EQ(at<std::uint32_t>(b, 20), 10u);
  EXPECT_EQ(std::memcmp(b.data() + 4 + 24, "right_hip", 10), 0);
  EXPECT_EQ(at<std::uint32_t>(b, 36), 11u);
  EXPECT_EQ(at<std::uint32_t>(b, 52), 9u);
  EXPECT_EQ(at<std::uint32_t>(b, 68), 10u);
  EXPECT_EQ(std::memcmp(b.data() + 4 + 72, "left_knee", 10), 0);
  EXPECT_EQ(at<std::uint32_t>(b, 84), 4u);
  EXPECT_EQ(at<double>(b, 88), 0.1);
  EXPECT_EQ(at<std::uint32_t>(b, 120), 4u);
  EXPECT_EQ(at<double>(b, 128 + 24), 4.0);
  EXPECT_EQ(at<std::uint32_t>(b, 160), 4u);
  EXPECT_EQ(at<double>(b, 168 + 8), -2.0);

  JointStateData d;
  ASSERT_TRUE(decode_joint_state(b, d));
  ASSERT_EQ(d.name_count, 4);
  EXPECT_EQ(d.name[1], "right_knee");
  EXPECT_EQ(d.position_count, 4);
  EXPECT_EQ(d.effort, cmd.tau_ff_Nm);

  // Without diagnostics /joint_states has an empty effort: count at 160, nothing after it.
  Observation obs;
  obs.joint_position_rad = {1, 2, 3, 4};
  const Bytes e = encoded(encode_joint_states(obs, nullptr, buf), buf);
  ASSERT_EQ(e.size(), 4u + 164u);
  EXPECT_EQ(at<std::uint32_t>(e, 160), 0u);
  ASSERT_TRUE(decode_joint_state(e, d));
  EXPECT_EQ(d.effort_count, 0);
  EXPECT_EQ(d.position, obs.joint_position_rad);
}

TEST(Messages, JointStateFromAnotherNodeWithTooManyJointsIsRejected) {
  std::array<std::uint8_t, 256> buf{};
  CdrWriter w(buf);
  w.i32(0);
  w.u32(0);
  w.string("base");
  w.count(5);
  for (int i = 0; i < 5; ++i) w.string("j");
  for (int i = 0; i < 3; ++i) w.f64_sequence({});
  ASSERT_TRUE(w.ok());
  JointStateData d;
  EXPECT_FALSE(decode_joint_state(std::span(buf).first(w.size()), d));
}

TEST(Messages, ObservationLayoutAndRoundTrip) {
  Observation obs;
  obs.time_s = 3.001;
  obs.joint_position_rad = {0.1, -0.2, 0.3, -0.4};
  obs.joint_velocity_radps = {1, 2, 3, 4};
  obs.pelvis_pitch_rad = 0.05;
  obs.pelvis_pitch_rate_radps = -0.5;
  obs.pelvis_accel_mps2 = {0.1, 0.2, 9.8};
  obs.boom_forward_speed_mps = 0.2;
  obs.contact_right = true;
  obs.contact_left = false;
  obs.bus_voltage_V = 11.5;
  obs.link_ok = true;
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  const Bytes b = encoded(encode_observation(obs, buf), buf);
  // header 0..12; time 16; joint_position 24..55; joint_velocity 56..87; pitch 88; rate 96;
  // accel 104..127; boom 128; contacts 136, 137; pad 138..143; bus_voltage 144; link_ok 152.
  ASSERT_EQ(b.size(), 4u + 153u);
  EXPECT_EQ(at<double>(b, 16), 3.001);
  EXPECT_EQ(at<double>(b, 24 + 8), -0.2);
  EXPECT_EQ(at<double>(b, 88), 0.05);
  EXPECT_EQ(at<double>(b, 104 + 16), 9.8);
  EXPECT_EQ(at<std::uint8_t>(b, 136), 1);
  EXPECT_EQ(at<std::uint8_t>(b, 137), 0);
  EXPECT_EQ(at<double>(b, 144), 11.5);
  EXPECT_EQ(at<std::uint8_t>(b, 152), 1);
  Observation back;
  back.bus_voltage_V = 0;
  HeaderData h;
  ASSERT_TRUE(decode_observation(b, back, &h));
  EXPECT_EQ(h.stamp.sec, 3);
  EXPECT_EQ(h.stamp.nanosec, 1000000u);
  EXPECT_EQ(back.time_s, obs.time_s);
  EXPECT_EQ(back.joint_velocity_radps, obs.joint_velocity_radps);
  EXPECT_EQ(back.pelvis_accel_mps2, obs.pelvis_accel_mps2);
  EXPECT_EQ(back.bus_voltage_V, 11.5);
  EXPECT_TRUE(back.contact_right);
  EXPECT_TRUE(back.link_ok);
}

TEST(Messages, ImuLayout) {
  Observation obs;
  obs.time_s = 0.5;
  obs.pelvis_pitch_rad = 0.3;
  obs.pelvis_pitch_rate_radps = 0.7;
  obs.pelvis_accel_mps2 = {1, 2, 3};
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  const Bytes b = encoded(encode_imu(obs, buf), buf);
  // frame_id "pelvis": length 7 at 8, text 12..18; orientation aligned to 24..55;
  // covariance 56..127; angular velocity 128..151; covariance 152..223; accel 224..247;
  // covariance 248..319.
  ASSERT_EQ(b.size(), 4u + 320u);
  EXPECT_EQ(at<std::uint32_t>(b, 8), 7u);
  EXPECT_EQ(std::memcmp(b.data() + 4 + 12, "pelvis", 7), 0);
  EXPECT_NEAR(at<double>(b, 24 + 8), std::sin(0.15), 1e-15);   // y
  EXPECT_NEAR(at<double>(b, 24 + 24), std::cos(0.15), 1e-15);  // w
  EXPECT_EQ(at<double>(b, 56), 0.0);  // covariance unknown (all zero), not "not provided" (-1)
  EXPECT_EQ(at<double>(b, 128 + 8), 0.7);
  EXPECT_EQ(at<double>(b, 224 + 16), 3.0);
  ImuData d;
  ASSERT_TRUE(decode_imu(b, d));
  EXPECT_EQ(d.header.frame_id, "pelvis");
  EXPECT_NEAR(imu_pitch_rad(d), 0.3, 1e-12);
}

TEST(Messages, WalkingStateLayoutAndRoundTrip) {
  ControllerState st;
  st.walk_state = WalkState::kWalking;
  st.stance = Side::kLeft;
  st.steps = 17;
  st.phase_time_s = 0.12;
  st.velocity_command_mps = 0.25;
  st.last_step_length_m = 0.06;
  st.fault_flags = 0x80000001u;
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  const Bytes b = encoded(encode_walking_state(st, 1.0, buf), buf);
  // walk_state 13, stance 14, pad 15, steps 16; phase 24; v_des 32; v_cmd 40; last step 48;
  // fault_flags 56..59.
  ASSERT_EQ(b.size(), 4u + 60u);
  EXPECT_EQ(at<std::uint8_t>(b, 13), 2);
  EXPECT_EQ(at<std::uint8_t>(b, 14), 1);
  EXPECT_EQ(at<std::int32_t>(b, 16), 17);
  EXPECT_EQ(at<double>(b, 24), 0.12);
  EXPECT_EQ(at<double>(b, 40), 0.25);
  EXPECT_EQ(at<double>(b, 48), 0.06);
  EXPECT_EQ(at<std::uint32_t>(b, 56), 0x80000001u);
  ControllerState back;
  ASSERT_TRUE(decode_walking_state(b, back));
  EXPECT_EQ(back.walk_state, WalkState::kWalking);
  EXPECT_EQ(back.stance, Side::kLeft);
  EXPECT_EQ(back.last_step_length_m, st.last_step_length_m);
  EXPECT_EQ(back.fault_flags, st.fault_flags);
}

TEST(Messages, TelemetryCarriesItsValuesAfterTheHeaderAndNamesThemInTheSchema) {
  const std::array<double, 3> values = {0.5, -2.0, 7.0};
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  const Bytes b = encoded(encode_telemetry(values, 2.5, buf), buf);
  // header 0..12, pad to 16, three float64.
  ASSERT_EQ(b.size(), 4u + 16u + 24u);
  EXPECT_EQ(at<double>(b, 16), 0.5);
  EXPECT_EQ(at<double>(b, 32), 7.0);
  std::array<double, 3> back{};
  HeaderData h;
  ASSERT_TRUE(decode_telemetry(b, back, &h));
  EXPECT_EQ(back, values);
  EXPECT_EQ(h.stamp.sec, 2);
  std::array<double, 2> fewer{};
  EXPECT_FALSE(decode_telemetry(b, fewer)) << "a count that does not match the message";
  const std::array<std::string_view, 3> names = {"a_m", "b_mps", "c"};
  const std::string schema = telemetry_schema(names);
  EXPECT_EQ(schema.rfind("std_msgs/Header header\nfloat64 a_m\nfloat64 b_mps\nfloat64 c\n", 0), 0u)
      << schema;
  EXPECT_NE(schema.find("MSG: std_msgs/Header"), std::string::npos);
  EXPECT_NE(schema.find("MSG: builtin_interfaces/Time"), std::string::npos) << schema;
  // The schema-driven decoder reads it back by name, as `stride log export-csv` does.
  MessageFlattener flat("stride_msgs/msg/ControllerTelemetry", schema);
  std::vector<std::string> cols, vals;
  ASSERT_TRUE(flat.flatten(b, cols, vals));
  ASSERT_EQ(cols.back(), "c");
  EXPECT_EQ(vals.back(), "7");
}

TEST(Messages, SimTruthAndPushForceRoundTrip) {
  Diagnostics d;
  d.base_x_m = 1.25;
  d.com_xd_mps = 0.2;
  d.current_A = {1, 2, 3, 4};
  d.push_force_N = {3.0, -1.0};
  d.servo_flags = 5;
  d.collapsed = true;
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  const Bytes b = encoded(encode_sim_truth(d, 4.0, buf), buf);
  // 7 doubles 16..71; five float64[4] 72..231; five float64[2] 232..311; servo_flags 312;
  // collapsed 316.
  ASSERT_EQ(b.size(), 4u + 317u);
  EXPECT_EQ(at<double>(b, 16), 1.25);
  EXPECT_EQ(at<double>(b, 296), 3.0);
  EXPECT_EQ(at<std::uint32_t>(b, 312), 5u);
  Diagnostics back;
  ASSERT_TRUE(decode_sim_truth(b, back));
  EXPECT_EQ(back.current_A, d.current_A);
  EXPECT_EQ(back.push_force_N, d.push_force_N);
  EXPECT_TRUE(back.collapsed);

  const Bytes w = encoded(encode_push_force(d, 4.0, buf), buf);
  ASSERT_EQ(w.size(), 4u + 16u + 48u);  // header 0..12, pad to 16, two Vector3
  WrenchData wd;
  ASSERT_TRUE(decode_wrench_stamped(w, wd));
  EXPECT_EQ(wd.force, (std::array<double, 3>{3.0, 0.0, -1.0}));
  EXPECT_EQ(wd.torque, (std::array<double, 3>{}));

  // The request, not the applied force.
  d.push_request_N = {2.5, 0.5};
  const Bytes pc = encoded(encode_propeller_command(d, 4.0, buf), buf);
  ASSERT_EQ(pc.size(), 4u + 16u + 48u);
  ASSERT_TRUE(decode_wrench_stamped(pc, wd));
  EXPECT_EQ(wd.force, (std::array<double, 3>{2.5, 0.0, 0.5}));
  EXPECT_EQ(wd.torque, (std::array<double, 3>{}));
  EXPECT_EQ(wd.header.stamp.sec, 4);
}

TEST(Messages, EncodeTopicSkipsTopicsTheRecordHasNoDataFor) {
  std::array<std::uint8_t, kMaxMessageBytes> buf{};
  CycleRecord full;
  full.has_diag = true;
  full.controller_count = 2;
  full.backend_count = 1;
  const CycleRecord bare;  // no Diagnostics, no telemetry
  for (const TopicInfo& t : kTopics) {
    EXPECT_GT(encode_topic(t.id, full, buf), 0u) << t.name;
    EXPECT_EQ(encode_topic(t.id, bare, buf) == 0, t.needs_diagnostics || t.telemetry) << t.name;
    EXPECT_EQ(&kTopics[static_cast<int>(t.id)], &t);
  }
}

TEST(Registry, NamesAndSchemas) {
  ASSERT_EQ(message_types().size(), static_cast<std::size_t>(kNumMessageTypes));
  for (int i = 0; i < kNumMessageTypes; ++i) {
    EXPECT_EQ(static_cast<int>(message_types()[i].type), i);
  }
  const MessageTypeInfo& js = message_type(MessageType::kJointState);
  EXPECT_EQ(js.ros_name, "sensor_msgs/msg/JointState");
  EXPECT_EQ(js.dds_name, "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(find_message_type("sensor_msgs::msg::dds_::Imu_"), &message_type(MessageType::kImu));
  EXPECT_EQ(find_message_type("stride_msgs/msg/WalkingState")->type, MessageType::kWalkingState);
  EXPECT_EQ(find_message_type("sensor_msgs/msg/Image"), nullptr);

  const std::string sep = "\n" + std::string(80, '=') + "\n";
  // Own text first, then dependencies depth first in sorted order, as rosbag2 writes them.
  const std::string_view imu = message_type(MessageType::kImu).schema;
  EXPECT_EQ(imu.find("# ROS 2 sensor_msgs/msg/Imu."), 0u);
  const auto q = imu.find(sep + "MSG: geometry_msgs/Quaternion\n");
  const auto v = imu.find(sep + "MSG: geometry_msgs/Vector3\n");
  const auto h = imu.find(sep + "MSG: std_msgs/Header\n");
  const auto t = imu.find(sep + "MSG: builtin_interfaces/Time\n");
  ASSERT_NE(q, std::string_view::npos);
  ASSERT_NE(t, std::string_view::npos);
  EXPECT_LT(q, v);
  EXPECT_LT(v, h);
  EXPECT_LT(h, t);
  EXPECT_NE(imu.find("float64[9] orientation_covariance"), std::string_view::npos);
  EXPECT_NE(imu.find("uint32 nanosec"), std::string_view::npos);

  // Relative names (`Wrench`, `Vector3` inside geometry_msgs) are qualified; each type once.
  const std::string_view ws = message_type(MessageType::kWrenchStamped).schema;
  const auto wr = ws.find(sep + "MSG: geometry_msgs/Wrench\n");
  const auto v3 = ws.find(sep + "MSG: geometry_msgs/Vector3\n");
  ASSERT_NE(wr, std::string_view::npos);
  EXPECT_LT(wr, v3);
  EXPECT_LT(v3, ws.find(sep + "MSG: std_msgs/Header\n"));
  EXPECT_EQ(ws.find("MSG: geometry_msgs/Vector3", v3 + sep.size() + 1), std::string_view::npos);
  // A message without nested types but with constants: constants are no dependencies.
  const std::string_view wk = message_type(MessageType::kWalkingState).schema;
  EXPECT_NE(wk.find("uint8 WALKING=2"), std::string_view::npos);
  EXPECT_EQ(wk.find("MSG: uint8"), std::string_view::npos);
  EXPECT_NE(wk.find("MSG: std_msgs/Header"), std::string_view::npos);
}

}  // namespace
}  // namespace stride::msg
