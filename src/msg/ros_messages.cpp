#include "msg/ros_messages.hpp"

#include <cmath>

#include "msg/cdr.hpp"
#include "msg/msg_schemas.hpp"  // generated from msg/ by msg_schemas.cmake

namespace stride::msg {
namespace {

constexpr std::array<MessageTypeInfo, kNumMessageTypes> kTypes = {{
    {MessageType::kObservation, "stride_msgs/msg/Observation",
     "stride_msgs::msg::dds_::Observation_", schema::kObservation},
    {MessageType::kJointCommand, "stride_msgs/msg/JointCommand",
     "stride_msgs::msg::dds_::JointCommand_", schema::kJointCommand},
    {MessageType::kJointState, "sensor_msgs/msg/JointState", "sensor_msgs::msg::dds_::JointState_",
     schema::kJointState},
    {MessageType::kImu, "sensor_msgs/msg/Imu", "sensor_msgs::msg::dds_::Imu_", schema::kImu},
    {MessageType::kContactState, "stride_msgs/msg/ContactState",
     "stride_msgs::msg::dds_::ContactState_", schema::kContactState},
    {MessageType::kWalkingState, "stride_msgs/msg/WalkingState",
     "stride_msgs::msg::dds_::WalkingState_", schema::kWalkingState},
    {MessageType::kSimTruth, "stride_msgs/msg/SimTruth", "stride_msgs::msg::dds_::SimTruth_",
     schema::kSimTruth},
    {MessageType::kWrenchStamped, "geometry_msgs/msg/WrenchStamped",
     "geometry_msgs::msg::dds_::WrenchStamped_", schema::kWrenchStamped},
    {MessageType::kControllerTelemetry,
     "stride_msgs/msg/ControllerTelemetry",
     "stride_msgs::msg::dds_::ControllerTelemetry_",
     {}},
    {MessageType::kBackendTelemetry,
     "stride_msgs/msg/BackendTelemetry",
     "stride_msgs::msg::dds_::BackendTelemetry_",
     {}},
}};

void write_header(CdrWriter& w, double stamp_s, std::string_view frame_id) {
  const Stamp s = to_stamp(stamp_s);
  w.i32(s.sec);
  w.u32(s.nanosec);
  w.string(frame_id);
}

void read_header(CdrReader& r, HeaderData* out) {
  HeaderData h;
  h.stamp.sec = r.i32();
  h.stamp.nanosec = r.u32();
  h.frame_id = r.string();
  if (out != nullptr) *out = h;
}

}  // namespace

std::span<const MessageTypeInfo> message_types() { return kTypes; }

const MessageTypeInfo& message_type(MessageType type) {
  return kTypes[static_cast<std::size_t>(type)];
}

const MessageTypeInfo* find_message_type(std::string_view name) {
  for (const auto& t : kTypes) {
    if (t.ros_name == name || t.dds_name == name) return &t;
  }
  return nullptr;
}

Stamp to_stamp(double time_s) {
  const double sec = std::floor(time_s);
  auto nanosec = static_cast<std::int64_t>(std::llround((time_s - sec) * 1e9));
  auto whole = static_cast<std::int64_t>(sec);
  if (nanosec >= 1000000000) {
    nanosec -= 1000000000;
    ++whole;
  }
  return {static_cast<std::int32_t>(whole), static_cast<std::uint32_t>(nanosec)};
}

double to_seconds(Stamp stamp) { return stamp.sec + 1e-9 * stamp.nanosec; }

std::size_t encode_observation(const Observation& obs, std::span<std::uint8_t> out) {
  CdrWriter w(out);
  write_header(w, obs.time_s, "");
  w.f64(obs.time_s);
  w.f64_array(obs.joint_position_rad);
  w.f64_array(obs.joint_velocity_radps);
  w.f64(obs.pelvis_pitch_rad);
  w.f64(obs.pelvis_pitch_rate_radps);
  w.f64_array(obs.pelvis_accel_mps2);
  w.f64(obs.boom_forward_speed_mps);
  w.boolean(obs.contact_right);
  w.boolean(obs.contact_left);
  w.f64(obs.bus_voltage_V);
  w.boolean(obs.link_ok);
  return w.size();
}

std::size_t encode_joint_command(const JointCommand& cmd, double stamp_s,
                                 std::span<std::uint8_t> out) {
  CdrWriter w(out);
  write_header(w, stamp_s, "");
  w.u8(static_cast<std::uint8_t>(cmd.mode));
  w.f64_array(cmd.q_des_rad);
  w.f64_array(cmd.qd_des_radps);
  w.f64_array(cmd.kp_Nm_per_rad);
  w.f64_array(cmd.kd_Nms_per_rad);
  w.f64_array(cmd.tau_ff_Nm);
  return w.size();
}

std::size_t encode_joint_state(double stamp_s, const JointArray* position,
                               const JointArray* velocity, const JointArray* effort,
                               std::span<std::uint8_t> out) {
  CdrWriter w(out);
  write_header(w, stamp_s, "");
  w.count(kNumJoints);
  for (std::string_view n : kJointNames) w.string(n);
  for (const JointArray* a : {position, velocity, effort}) {
    if (a != nullptr) {
      w.f64_sequence(*a);
    } else {
      w.f64_sequence({});
    }
  }
  return w.size();
}

std::size_t encode_joint_states(const Observation& obs, const Diagnostics* diag,
                                std::span<std::uint8_t> out) {
  return encode_joint_state(obs.time_s, &obs.joint_position_rad, &obs.joint_velocity_radps,
                            diag != nullptr ? &diag->torque_Nm : nullptr, out);
}

std::size_t encode_joint_targets(const JointCommand& cmd, double stamp_s,
                                 std::span<std::uint8_t> out) {
  return encode_joint_state(stamp_s, &cmd.q_des_rad, &cmd.qd_des_radps, &cmd.tau_ff_Nm, out);
}

std::size_t encode_imu(const Observation& obs, std::span<std::uint8_t> out) {
  static constexpr std::array<double, 9> kUnknownCovariance{};
  CdrWriter w(out);
  write_header(w, obs.time_s, kImuFrameId);
  const double half = 0.5 * obs.pelvis_pitch_rad;
  w.f64_array(std::array<double, 4>{0.0, std::sin(half), 0.0, std::cos(half)});
  w.f64_array(kUnknownCovariance);
  w.f64_array(std::array<double, 3>{0.0, obs.pelvis_pitch_rate_radps, 0.0});
  w.f64_array(kUnknownCovariance);
  w.f64_array(obs.pelvis_accel_mps2);
  w.f64_array(kUnknownCovariance);
  return w.size();
}

std::size_t encode_contacts(const Observation& obs, std::span<std::uint8_t> out) {
  CdrWriter w(out);
  write_header(w, obs.time_s, "");
  w.boolean(obs.contact_right);
  w.boolean(obs.contact_left);
  return w.size();
}

std::size_t encode_walking_state(const ControllerState& st, double stamp_s,
                                 std::span<std::uint8_t> out) {
  CdrWriter w(out);
  write_header(w, stamp_s, "");
  w.u8(static_cast<std::uint8_t>(st.walk_state));
  w.u8(static_cast<std::uint8_t>(st.stance));
  w.i32(st.steps);
  w.f64(st.phase_time_s);
  w.f64(st.velocity_desired_mps);
  w.f64(st.velocity_command_mps);
  w.f64(st.last_step_length_m);
  w.u32(st.fault_flags);
  return w.size();
}

std::size_t encode_telemetry(std::span<const double> values, double stamp_s,
                             std::span<std::uint8_t> out) {
  CdrWriter w(out);
  write_header(w, stamp_s, "");
  for (double v : values) w.f64(v);
  return w.size();
}

std::size_t encode_sim_truth(const Diagnostics& d, double stamp_s, std::span<std::uint8_t> out) {
  CdrWriter w(out);
  write_header(w, stamp_s, "");
  w.f64(d.base_x_m);
  w.f64(d.base_z_m);
  w.f64(d.base_xd_mps);
  w.f64(d.pitch_rad);
  w.f64(d.com_x_m);
  w.f64(d.com_z_m);
  w.f64(d.com_xd_mps);
  w.f64_array(d.q_rad);
  w.f64_array(d.qd_radps);
  w.f64_array(d.torque_Nm);
  w.f64_array(d.voltage_V);
  w.f64_array(d.current_A);
  w.f64_array(d.foot_force_N);
  w.f64_array(d.foot_x_m);
  w.f64_array(d.foot_xd_mps);
  w.f64_array(d.push_request_N);
  w.f64_array(d.push_force_N);
  w.u32(d.servo_flags);
  w.boolean(d.collapsed);
  return w.size();
}

std::size_t encode_push_force(const Diagnostics& d, double stamp_s, std::span<std::uint8_t> out) {
  CdrWriter w(out);
  write_header(w, stamp_s, "");
  w.f64_array(std::array<double, 3>{d.push_force_N[0], 0.0, d.push_force_N[1]});
  w.f64_array(std::array<double, 3>{});
  return w.size();
}

std::size_t encode_propeller_command(const Diagnostics& d, double stamp_s,
                                     std::span<std::uint8_t> out) {
  CdrWriter w(out);
  write_header(w, stamp_s, "");
  w.f64_array(std::array<double, 3>{d.push_request_N[0], 0.0, d.push_request_N[1]});
  w.f64_array(std::array<double, 3>{});
  return w.size();
}

std::size_t encode_topic(TopicId topic, const CycleRecord& rec, std::span<std::uint8_t> out) {
  const Observation& obs = rec.obs;
  const Diagnostics* diag = rec.diagnostics();
  const double t = obs.time_s;
  switch (topic) {
    case TopicId::kObservation:
      return encode_observation(obs, out);
    case TopicId::kJointCommand:
      return encode_joint_command(rec.cmd, t, out);
    case TopicId::kJointStates:
      return encode_joint_states(obs, diag, out);
    case TopicId::kJointTargets:
      return encode_joint_targets(rec.cmd, t, out);
    case TopicId::kImu:
      return encode_imu(obs, out);
    case TopicId::kContacts:
      return encode_contacts(obs, out);
    case TopicId::kWalkingState:
      return encode_walking_state(rec.state, t, out);
    case TopicId::kSimTruth:
      return diag != nullptr ? encode_sim_truth(*diag, t, out) : 0;
    case TopicId::kPushForce:
      return diag != nullptr ? encode_push_force(*diag, t, out) : 0;
    case TopicId::kPropellerCommand:
      return diag != nullptr ? encode_propeller_command(*diag, t, out) : 0;
    case TopicId::kControllerTelemetry:
      return rec.controller_count > 0 ? encode_telemetry(rec.controller_values(), t, out) : 0;
    case TopicId::kBackendTelemetry:
      return rec.backend_count > 0 ? encode_telemetry(rec.backend_values(), t, out) : 0;
  }
  return 0;
}

bool decode_observation(std::span<const std::uint8_t> in, Observation& obs, HeaderData* header) {
  CdrReader r(in);
  read_header(r, header);
  obs.time_s = r.f64();
  r.f64_array(obs.joint_position_rad);
  r.f64_array(obs.joint_velocity_radps);
  obs.pelvis_pitch_rad = r.f64();
  obs.pelvis_pitch_rate_radps = r.f64();
  r.f64_array(obs.pelvis_accel_mps2);
  obs.boom_forward_speed_mps = r.f64();
  obs.contact_right = r.boolean();
  obs.contact_left = r.boolean();
  obs.bus_voltage_V = r.f64();
  obs.link_ok = r.boolean();
  return r.ok();
}

bool decode_joint_command(std::span<const std::uint8_t> in, JointCommand& cmd, HeaderData* header) {
  CdrReader r(in);
  read_header(r, header);
  const std::uint8_t mode = r.u8();
  if (mode > static_cast<std::uint8_t>(JointMode::kActive)) return false;
  cmd.mode = static_cast<JointMode>(mode);
  r.f64_array(cmd.q_des_rad);
  r.f64_array(cmd.qd_des_radps);
  r.f64_array(cmd.kp_Nm_per_rad);
  r.f64_array(cmd.kd_Nms_per_rad);
  r.f64_array(cmd.tau_ff_Nm);
  return r.ok();
}

bool decode_joint_state(std::span<const std::uint8_t> in, JointStateData& out) {
  CdrReader r(in);
  read_header(r, &out.header);
  out.name_count = static_cast<int>(r.count(kNumJoints));
  for (int i = 0; i < out.name_count; ++i) out.name[i] = r.string();
  out.position_count = static_cast<int>(r.f64_sequence(out.position));
  out.velocity_count = static_cast<int>(r.f64_sequence(out.velocity));
  out.effort_count = static_cast<int>(r.f64_sequence(out.effort));
  return r.ok();
}

bool decode_imu(std::span<const std::uint8_t> in, ImuData& out) {
  CdrReader r(in);
  read_header(r, &out.header);
  r.f64_array(out.orientation_xyzw);
  r.f64_array(out.orientation_covariance);
  r.f64_array(out.angular_velocity);
  r.f64_array(out.angular_velocity_covariance);
  r.f64_array(out.linear_acceleration);
  r.f64_array(out.linear_acceleration_covariance);
  return r.ok();
}

double imu_pitch_rad(const ImuData& imu) {
  return 2.0 * std::atan2(imu.orientation_xyzw[1], imu.orientation_xyzw[3]);
}

bool decode_contacts(std::span<const std::uint8_t> in, ContactData& out) {
  CdrReader r(in);
  read_header(r, &out.header);
  out.right = r.boolean();
  out.left = r.boolean();
  return r.ok();
}

bool decode_walking_state(std::span<const std::uint8_t> in, ControllerState& st,
                          HeaderData* header) {
  CdrReader r(in);
  read_header(r, header);
  const std::uint8_t walk = r.u8();
  const std::uint8_t stance = r.u8();
  if (walk > static_cast<std::uint8_t>(WalkState::kFallen) || stance > 1) return false;
  st.walk_state = static_cast<WalkState>(walk);
  st.stance = static_cast<Side>(stance);
  st.steps = r.i32();
  st.phase_time_s = r.f64();
  st.velocity_desired_mps = r.f64();
  st.velocity_command_mps = r.f64();
  st.last_step_length_m = r.f64();
  st.fault_flags = r.u32();
  return r.ok();
}

bool decode_telemetry(std::span<const std::uint8_t> in, std::span<double> values,
                      HeaderData* header) {
  CdrReader r(in);
  read_header(r, header);
  for (double& v : values) v = r.f64();
  return r.ok() && r.remaining() == 0;
}

std::string telemetry_schema(std::span<const std::string_view> names) {
  std::string text = "std_msgs/Header header\n";
  for (std::string_view n : names) {
    text += "float64 ";
    text += n;
    text += '\n';
  }
  // The dependency, as msg_schemas.cmake writes them for the fixed messages.
  text += "\n" + std::string(80, '=') + "\nMSG: std_msgs/Header\n";
  text += schema::kHeader;
  return text;
}

bool decode_sim_truth(std::span<const std::uint8_t> in, Diagnostics& d, HeaderData* header) {
  CdrReader r(in);
  read_header(r, header);
  d.base_x_m = r.f64();
  d.base_z_m = r.f64();
  d.base_xd_mps = r.f64();
  d.pitch_rad = r.f64();
  d.com_x_m = r.f64();
  d.com_z_m = r.f64();
  d.com_xd_mps = r.f64();
  r.f64_array(d.q_rad);
  r.f64_array(d.qd_radps);
  r.f64_array(d.torque_Nm);
  r.f64_array(d.voltage_V);
  r.f64_array(d.current_A);
  r.f64_array(d.foot_force_N);
  r.f64_array(d.foot_x_m);
  r.f64_array(d.foot_xd_mps);
  r.f64_array(d.push_request_N);
  r.f64_array(d.push_force_N);
  d.servo_flags = r.u32();
  d.collapsed = r.boolean();
  return r.ok();
}

bool decode_wrench_stamped(std::span<const std::uint8_t> in, WrenchData& out) {
  CdrReader r(in);
  read_header(r, &out.header);
  r.f64_array(out.force);
  r.f64_array(out.torque);
  return r.ok();
}

}  // namespace stride::msg
