#include "runtime/csv_log.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace stride::runtime {
namespace {

// One row in a fixed buffer. std::to_chars(general, 9) prints what printf's "%.9g" prints,
// without locale lookups or a format string to interpret.
struct Row {
  char buf[8192];
  char* end = buf;
  char* const last = buf + sizeof(buf) - 32;  // room for one more field and the newline
  void sep() {
    if (end != buf) *end++ = ',';
  }
  void add(double v) {
    sep();
    if (end < last) end = std::to_chars(end, last, v, std::chars_format::general, 9).ptr;
  }
  void add_int(long v) {
    sep();
    if (end < last) end = std::to_chars(end, last, v).ptr;
  }
  void add_time(double t) {
    sep();
    if (end < last) end = std::to_chars(end, last, t, std::chars_format::fixed, 6).ptr;
  }
};

std::string joint_columns(std::string_view prefix, std::string_view suffix) {
  std::string h;
  for (auto j : kJointNames) {
    h += ',';
    h += prefix;
    h += j;
    h += suffix;
  }
  return h;
}

}  // namespace

std::vector<std::string> CsvLog::core_columns() {
  std::vector<std::string> cols;
  std::string h = header({});
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = h.find(',', start);
    cols.push_back(h.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cols;
}

std::string CsvLog::header(const TelemetryNames& names) {
  std::string h = "time_s,state,stance,steps,phase_s,v_des_mps,v_cmd_mps,last_step_length_m";
  h += joint_columns("q_des_", "_rad");
  h += joint_columns("q_", "_rad");
  h += joint_columns("qd_des_", "_radps");
  h += joint_columns("qd_", "_radps");
  h += joint_columns("tau_ff_", "_Nm");
  h += ",pitch_rad,pitch_rate_radps,contact_right,contact_left,fault_flags";
  h += joint_columns("torque_", "_Nm");
  h += joint_columns("voltage_", "_V");
  h += joint_columns("current_", "_A");
  h += joint_columns("q_true_", "_rad");
  h += joint_columns("qd_true_", "_radps");
  h += ",base_x_m,base_z_m,base_xd_mps,com_xd_mps,foot_force_right_N,foot_force_left_N,"
       "servo_flags,stance_foot_xd_mps,push_request_x_N,push_request_z_N,push_force_x_N,"
       "push_force_z_N";
  for (std::string_view n : names.controller) (h += ',') += n;
  for (std::string_view n : names.backend) (h += ',') += n;
  return h;
}

CsvLog::CsvLog(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  }
  constexpr std::size_t kBufferBytes = 1 << 16;
  buffer_ = std::make_unique<char[]>(kBufferBytes);
  std::setvbuf(file_, buffer_.get(), _IOFBF, kBufferBytes);
}

CsvLog::~CsvLog() {
  if (file_ != nullptr) std::fclose(file_);
}

void CsvLog::begin(const TelemetryNames& names) {
  const std::string h = header(names) + "\n";
  std::fwrite(h.data(), 1, h.size(), file_);
}

void CsvLog::write(const CycleRecord& rec) {
  const Observation& obs = rec.obs;
  const JointCommand& cmd = rec.cmd;
  const ControllerState& st = rec.state;
  const Diagnostics& d = rec.diag;  // all-default when the back-end has none
  // What the back-end does not fill (or has no diagnostics for at all) is "nan", not a default
  // zero that reads as a measurement.
  const auto filled = [&](DiagnosticSource s) {
    return rec.has_diag && s == DiagnosticSource::kMeasured;
  };
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  Row r;
  const auto add_if = [&r](bool has, double v) { r.add(has ? v : kNone); };
  r.add_time(obs.time_s);
  r.add_int(static_cast<int>(st.walk_state));
  r.add_int(static_cast<int>(st.stance));
  r.add_int(st.steps);
  r.add(st.phase_time_s);
  r.add(st.velocity_desired_mps);
  r.add(st.velocity_command_mps);
  r.add(st.last_step_length_m);
  for (double v : cmd.q_des_rad) r.add(v);
  for (double v : obs.joint_position_rad) r.add(v);
  for (double v : cmd.qd_des_radps) r.add(v);
  for (double v : obs.joint_velocity_radps) r.add(v);
  for (double v : cmd.tau_ff_Nm) r.add(v);
  r.add(obs.pelvis_pitch_rad);
  r.add(obs.pelvis_pitch_rate_radps);
  r.add_int(obs.contact_right);
  r.add_int(obs.contact_left);
  r.add_int(st.fault_flags);
  const DiagnosticFields& f = d.fields;
  for (double v : d.torque_Nm) add_if(filled(f.torque), v);
  for (double v : d.voltage_V) add_if(filled(f.voltage), v);
  for (double v : d.current_A) add_if(filled(f.current), v);
  for (double v : d.q_rad) add_if(filled(f.joints), v);
  for (double v : d.qd_radps) add_if(filled(f.joints), v);
  add_if(filled(f.boom), d.base_x_m);
  add_if(filled(f.base_z), d.base_z_m);
  add_if(filled(f.boom), d.base_xd_mps);
  add_if(filled(f.com), d.com_xd_mps);
  add_if(filled(f.feet), d.foot_force_N[0]);
  add_if(filled(f.feet), d.foot_force_N[1]);
  r.add_int(d.servo_flags);
  add_if(filled(f.feet), d.foot_xd_mps[static_cast<int>(st.stance)]);
  add_if(filled(f.push), d.push_request_N[0]);
  add_if(filled(f.push), d.push_request_N[1]);
  add_if(filled(f.push), d.push_force_N[0]);
  add_if(filled(f.push), d.push_force_N[1]);
  for (double v : rec.controller_values()) r.add(v);
  for (double v : rec.backend_values()) r.add(v);
  *r.end++ = '\n';
  std::fwrite(r.buf, 1, static_cast<std::size_t>(r.end - r.buf), file_);
}

void CsvLog::end() {
  if (file_ == nullptr) return;
  const bool failed = std::ferror(file_) != 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed || !closed) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace stride::runtime
