#include "runtime/csv_log.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace stride::runtime {
namespace {

// Appends ",%.9g" without snprintf's locale handling cost mattering; values are small doubles.
struct Row {
  char buf[4096];
  int n = 0;
  void add(double v) { n += std::snprintf(buf + n, sizeof(buf) - n, ",%.9g", v); }
  void add_int(long v) { n += std::snprintf(buf + n, sizeof(buf) - n, ",%ld", v); }
};

}  // namespace

std::string CsvLog::header() {
  std::string h = "time_s,state,stance,steps,phase_s,v_des_mps,v_cmd_mps";
  for (auto o : kOutputNames) h += ",y_des_" + std::string(o);
  for (auto o : kOutputNames) h += ",y_act_" + std::string(o);
  for (auto j : kJointNames) h += ",q_des_" + std::string(j) + "_rad";
  for (auto j : kJointNames) h += ",q_" + std::string(j) + "_rad";
  for (auto j : kJointNames) h += ",qd_des_" + std::string(j) + "_radps";
  for (auto j : kJointNames) h += ",qd_" + std::string(j) + "_radps";
  for (auto j : kJointNames) h += ",tau_ff_" + std::string(j) + "_Nm";
  h += ",hlip_p_m,hlip_v_mps,hlip_p_pred_m,hlip_v_pred_mps,step_length_m,last_step_length_m";
  h += ",ik_error,ik_iterations,pitch_rad,pitch_rate_radps,contact_right,contact_left";
  for (auto j : kJointNames) h += ",torque_" + std::string(j) + "_Nm";
  for (auto j : kJointNames) h += ",voltage_" + std::string(j) + "_V";
  for (auto j : kJointNames) h += ",current_" + std::string(j) + "_A";
  for (auto j : kJointNames) h += ",q_true_" + std::string(j) + "_rad";
  for (auto j : kJointNames) h += ",qd_true_" + std::string(j) + "_radps";
  h += ",base_x_m,base_z_m,base_xd_mps,com_xd_mps,foot_force_right_N,foot_force_left_N,"
       "servo_flags,fault_flags";
  h += ",stance_foot_xd_mps,terrain,push_request_x_N,push_request_z_N,push_force_x_N,"
       "push_force_z_N,push_throttle_x,push_throttle_z";
  return h;
}

CsvLog::CsvLog(const std::string& path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  }
  constexpr std::size_t kBufferBytes = 1 << 16;
  buffer_ = std::make_unique<char[]>(kBufferBytes);
  std::setvbuf(file_, buffer_.get(), _IOFBF, kBufferBytes);
  const std::string h = header() + "\n";
  std::fwrite(h.data(), 1, h.size(), file_);
}

CsvLog::~CsvLog() {
  if (file_ != nullptr) std::fclose(file_);
}

void CsvLog::write(const Observation& obs, const JointCommand& cmd, const ControllerState& st,
                   const Diagnostics* diag) {
  Row r;
  r.n = std::snprintf(r.buf, sizeof(r.buf), "%.6f", obs.time_s);
  r.add_int(static_cast<int>(st.walk_state));
  r.add_int(static_cast<int>(st.stance));
  r.add_int(st.steps);
  r.add(st.phase_time_s);
  r.add(st.velocity_desired_mps);
  r.add(st.velocity_command_mps);
  for (double v : st.output_desired) r.add(v);
  for (double v : st.output_actual) r.add(v);
  for (double v : cmd.q_des_rad) r.add(v);
  for (double v : obs.joint_position_rad) r.add(v);
  for (double v : cmd.qd_des_radps) r.add(v);
  for (double v : obs.joint_velocity_radps) r.add(v);
  for (double v : cmd.tau_ff_Nm) r.add(v);
  r.add(st.hlip_p_m);
  r.add(st.hlip_v_mps);
  r.add(st.hlip_p_pred_m);
  r.add(st.hlip_v_pred_mps);
  r.add(st.step_length_m);
  r.add(st.last_step_length_m);
  r.add(st.ik_error);
  r.add_int(st.ik_iterations);
  r.add(obs.pelvis_pitch_rad);
  r.add(obs.pelvis_pitch_rate_radps);
  r.add_int(obs.contact_right);
  r.add_int(obs.contact_left);
  const Diagnostics zero{};
  const Diagnostics& d = diag != nullptr ? *diag : zero;
  for (double v : d.torque_Nm) r.add(v);
  for (double v : d.voltage_V) r.add(v);
  for (double v : d.current_A) r.add(v);
  for (double v : d.q_rad) r.add(v);
  for (double v : d.qd_radps) r.add(v);
  r.add(d.base_x_m);
  r.add(d.base_z_m);
  r.add(d.base_xd_mps);
  r.add(d.com_xd_mps);
  r.add(d.foot_force_N[0]);
  r.add(d.foot_force_N[1]);
  r.add_int(d.servo_flags);
  r.add_int(st.fault_flags);
  const int stance = static_cast<int>(st.stance);
  r.add(d.foot_xd_mps[stance]);
  r.add_int(d.terrain_under_foot[stance]);
  r.add(d.push_request_N[0]);
  r.add(d.push_request_N[1]);
  r.add(d.push_force_N[0]);
  r.add(d.push_force_N[1]);
  r.add_int(d.push_throttle[0]);
  r.add_int(d.push_throttle[1]);
  r.buf[r.n++] = '\n';
  std::fwrite(r.buf, 1, r.n, file_);
}

}  // namespace stride::runtime
