#include "runtime/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace stride::runtime {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// 100 Hz is plenty to place a window's start and keeps the trace small; the sums in each sample
// cover every cycle.
constexpr double kTracePeriod_s = 0.01;
// Below this the robot stepped in place: a cost of transport would divide by noise.
constexpr double kCotMinDistance_m = 0.02;
constexpr double kPushBefore_s = 3.0;  // steps that land this long before the push
constexpr double kPushAfter_s = 5.0;   // steps that land in this last part of the run

bool measured(DiagnosticSource s) { return s == DiagnosticSource::kMeasured; }

/// Earlier of two times, NaN standing for "never".
double earliest(double a, double b) {
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  return std::min(a, b);
}

}  // namespace

std::string_view name(Outcome outcome) {
  constexpr std::array<std::string_view, 4> kNames = {"walked", "fell", "fault", "interrupted"};
  return kNames[static_cast<int>(outcome)];
}

std::string_view headline(Outcome outcome) {
  constexpr std::array<std::string_view, 4> kHeadlines = {"walked", "FELL", "FAULT", "interrupted"};
  return kHeadlines[static_cast<int>(outcome)];
}

std::string_view name(FaultHandling handling) {
  constexpr std::array<std::string_view, 4> kNames = {"", "recovered", "safe_state", "unhandled"};
  return kNames[static_cast<int>(handling)];
}

std::string outcome_note(const Summary& summary) {
  return summary.outcome == Outcome::kWalked ? std::string() : " (" + summary.outcome_reason + ")";
}

std::string fixed3(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "none" : (value > 0 ? "inf" : "-inf");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", value);
  const std::string text(buf);
  return text == "-0.000" ? "0.000" : text;
}

std::string result_line(std::string_view label, const Summary& s) {
  const std::string_view outcome = headline(s.outcome);
  char duration[32];
  std::snprintf(duration, sizeof duration, "%.1f", s.duration_s);
  std::string line;
  line.reserve(160);
  line.append(label).append(": ").append(outcome).append(" after ").append(duration).append(" s");
  line.append(outcome_note(s)).append(", ").append(std::to_string(s.steps));
  line.append(s.steps == 1 ? " step" : " steps");
  line.append(", v = ").append(fixed3(s.mean_velocity_mps)).append(" m/s (desired ");
  line.append(fixed3(s.velocity_desired_mps)).append(", error ");
  line.append(fixed3(s.velocity_error_mps)).append(")");
  return line;
}

void attribute_backend_fault(Summary& summary, const LoopResult& loop,
                             const std::string& backend_fault) {
  if (backend_fault.empty()) return;
  const bool link_fault = summary.outcome == Outcome::kFault && loop.end != LoopEnd::kStopRequested;
  if (summary.outcome != Outcome::kWalked && !link_fault) return;
  summary.outcome = Outcome::kFault;
  summary.outcome_reason = "the back-end: " + backend_fault;
  summary.fell = false;
}

MetricsAccumulator::MetricsAccumulator(const MetricsSetup& setup)
    : mass_kg_(setup.total_mass_kg),
      v_limit_V_(setup.voltage_limit_V),
      dt_s_(setup.control_period_s),
      gravity_mps2_(setup.gravity_mps2),
      motor_(setup.motor) {
  trace_.reserve(1 << 16);
  steps_.reserve(1 << 12);
}

void MetricsAccumulator::begin(const TelemetryNames& names) {
  const auto find = [&](std::string_view n) {
    for (std::size_t i = 0; i < names.controller.size(); ++i) {
      if (names.controller[i] == n) return static_cast<int>(i);
    }
    return -1;
  };
  constexpr std::string_view kDesired = "y_des_", kActual = "y_act_";
  for (std::string_view n : names.controller) {
    if (!n.starts_with(kDesired)) continue;
    const std::string output(n.substr(kDesired.size()));
    const int actual = find(std::string(kActual) + output);
    if (actual < 0) continue;
    output_names_.push_back(output);
    output_index_.emplace_back(find(n), actual);
  }
  out_sq_.assign(output_names_.size(), 0.0);
  ik_error_index_ = find("ik_error");
  ik_ok_index_ = find("ik_ok");
}

void MetricsAccumulator::write(const CycleRecord& rec) {
  const Observation& obs = rec.obs;
  const ControllerState& st = rec.state;
  const Diagnostics* diag = rec.diagnostics();
  const std::span<const double> tel = rec.controller_values();
  const auto value = [&](int i) {
    return i >= 0 && i < static_cast<int>(tel.size()) ? tel[i] : 0.0;
  };
  final_state_ = static_cast<int>(st.walk_state);
  v_des_ = st.velocity_desired_mps;
  if (!obs.link_ok && std::isnan(link_down_at_s_)) link_down_at_s_ = obs.time_s;
  if (st.walk_state == WalkState::kFallen) {
    if (std::isnan(fell_at_s_)) {
      fell_at_s_ = obs.time_s;
      fall_fault_flags_ = st.fault_flags;
    }
    faults_ |= st.fault_flags;
  }
  const bool walking = st.walk_state == WalkState::kWalking;
  if (walking) {
    ++walking_cycles_;
    for (std::size_t i = 0; i < output_index_.size(); ++i) {
      const double e = value(output_index_[i].first) - value(output_index_[i].second);
      out_sq_[i] += e * e;
    }
    double jsq = 0.0;
    for (int j = 0; j < kNumJoints; ++j) {
      const double e = rec.cmd.q_des_rad[j] - obs.joint_position_rad[j];
      jsq += e * e;
    }
    joint_sq_ += jsq / kNumJoints;
    const double ik_error = value(ik_error_index_);
    ik_sq_ += ik_error * ik_error;
    if (ik_ok_index_ >= 0 && value(ik_ok_index_) == 0.0) ++ik_failures_;
  }
  if (diag != nullptr && !have_diag_) {
    have_diag_ = true;
    fields_ = diag->fields;
    // Power is V I; without a current (or torque) measurement the motor law gives it from the
    // measured voltage and joint speed: tau = k_t N (V - k_e N w) / R, I = tau / (k_t N).
    const bool model_inputs = measured(fields_.voltage) && measured(fields_.joints);
    // Power V I needs the voltage with the current; work tau w the joint speed with the torque.
    const auto provenance = [&](DiagnosticSource s, DiagnosticSource with) {
      if (measured(s) && measured(with)) return Provenance::kMeasured;
      return model_inputs ? Provenance::kEstimated : Provenance::kAbsent;
    };
    electrical_ = provenance(fields_.current, fields_.voltage);
    mechanical_ = provenance(fields_.torque, fields_.joints);
  }
  const double x = diag != nullptr ? diag->base_x_m : kNaN;
  if (st.steps > last_steps_) {
    steps_.push_back({obs.time_s, x, st.last_step_length_m});
    last_steps_ = st.steps;
  }
  if (diag == nullptr) return;
  ++diag_cycles_;
  push_start_s_ = measured(fields_.push) ? diag->push_start_s : kNaN;
  if (diag->collapsed && measured(fields_.collapsed) && std::isnan(collapsed_at_s_)) {
    collapsed_at_s_ = obs.time_s;
  }
  bool saturated = false;
  for (int j = 0; j < kNumJoints; ++j) {
    const double v = diag->voltage_V[j], w = diag->qd_radps[j];
    const double tau =
        electrical_ == Provenance::kEstimated || mechanical_ == Provenance::kEstimated
            ? motor_.voltage_gain_Nm_per_V() * v - motor_.back_emf_damping_Nms_per_rad() * w
            : 0.0;
    const double current = electrical_ == Provenance::kEstimated
                               ? tau / (motor_.torque_constant_Nm_per_A * motor_.gear_ratio)
                               : diag->current_A[j];
    const double torque = mechanical_ == Provenance::kEstimated ? tau : diag->torque_Nm[j];
    now_.e_el += std::max(0.0, v * current) * dt_s_;
    now_.e_mech += std::max(0.0, torque * w) * dt_s_;
    peak_tau_ = std::max(peak_tau_, std::abs(torque));
    saturated |= std::abs(v) >= v_limit_V_ * 0.999;
  }
  saturated_cycles_ += saturated;
  now_.t = obs.time_s;
  now_.x = x;
  now_.com_xd += diag->com_xd_mps;
  now_.com_xd_sq += diag->com_xd_mps * diag->com_xd_mps;
  ++now_.cycles;
  if (walking) {
    const double slip = diag->foot_xd_mps[static_cast<int>(st.stance)];
    now_.slip_sq += slip * slip;
    ++now_.walking;
  }
  if (trace_.empty() || obs.time_s - trace_.back().t >= kTracePeriod_s - 1e-12) {
    trace_.push_back(now_);
  }
}

void MetricsAccumulator::fill_summary_windows(Summary& s, double duration_s) const {
  // The last half: from the first sample at or after duration_s / 2 to the last cycle.
  const auto first = std::lower_bound(trace_.begin(), trace_.end(), duration_s / 2.0 - 1e-9,
                                      [](const Sample& smp, double t) { return smp.t < t; });
  if (first == trace_.end() || !(now_.t > first->t)) return;
  const Sample& a = *first;
  const Sample& b = now_;
  const double window_s = b.t - a.t;
  s.last_half_start_s = a.t;
  s.last_half_end_s = b.t;

  // Each step's mean speed, from the touchdown before it to its own.
  const auto step_error = [&](std::size_t k) {
    const Step& p = steps_[k - 1];
    const Step& q = steps_[k];
    return std::abs((q.x - p.x) / (q.t - p.t) - v_des_);
  };
  const auto mean_over_steps = [&](double from_s, double to_s, auto&& of) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 1; k < steps_.size(); ++k) {
      if (steps_[k].t > from_s && steps_[k].t <= to_s && steps_[k].t > steps_[k - 1].t) {
        sum += of(k);
        ++n;
      }
    }
    return n > 0 ? sum / n : kNaN;
  };
  const auto length = [&](std::size_t k) { return steps_[k].length; };

  if (measured(fields_.boom)) {
    s.mean_velocity_mps = (b.x - a.x) / window_s;
    s.velocity_error_mps = std::abs(s.mean_velocity_mps - v_des_);
    s.step_velocity_error_mps = mean_over_steps(a.t, b.t, step_error);
    s.distance_window_m = std::abs(b.x - a.x);
  }
  // Step lengths are the controller's own measurement: they need no diagnostics. (The first
  // touchdown counts here too; it has no previous one for a speed.)
  {
    double sum = 0.0;
    int n = 0;
    for (const Step& st : steps_) {
      if (st.t > a.t && st.t <= b.t) {
        sum += st.length;
        ++n;
      }
    }
    s.step_length_mean_m = n > 0 ? sum / n : kNaN;
  }
  const double weight_N = mass_kg_ * gravity_mps2_;
  const bool moved = s.distance_window_m > kCotMinDistance_m;
  if (electrical_ != Provenance::kAbsent) {
    s.energy_window_J = b.e_el - a.e_el;
    s.power_mean_W = s.energy_window_J / window_s;
    s.cot = moved ? s.energy_window_J / (weight_N * s.distance_window_m) : kNaN;
  }
  if (mechanical_ != Provenance::kAbsent) {
    s.cot_mechanical = moved ? (b.e_mech - a.e_mech) / (weight_N * s.distance_window_m) : kNaN;
  }
  const long n = b.cycles - a.cycles;
  if (measured(fields_.com) && n > 0) {
    s.com_velocity_mean_mps = (b.com_xd - a.com_xd) / static_cast<double>(n);
    const double mean_sq = (b.com_xd_sq - a.com_xd_sq) / static_cast<double>(n);
    s.com_velocity_std_mps =
        std::sqrt(std::max(0.0, mean_sq - s.com_velocity_mean_mps * s.com_velocity_mean_mps));
  }
  const long n_walk = b.walking - a.walking;
  if (measured(fields_.feet) && n_walk > 0) {
    s.stance_slip_rms_mps = std::sqrt((b.slip_sq - a.slip_sq) / static_cast<double>(n_walk));
  }

  const double push_s = push_start_s_;
  if (std::isfinite(push_s) && push_s >= 0.0) {
    s.has_push = true;
    s.push_start_s = push_s;
    if (measured(fields_.boom)) {
      s.push_step_velocity_error_before_mps =
          mean_over_steps(push_s - kPushBefore_s - 1e-9, push_s - 1e-9, step_error);
      s.push_step_velocity_error_after_mps =
          mean_over_steps(duration_s - kPushAfter_s - 1e-9, b.t, step_error);
    }
    s.push_step_length_mean_after_m =
        mean_over_steps(duration_s - kPushAfter_s - 1e-9, b.t, length);
  }
}

void MetricsAccumulator::fill_outcome(Summary& s, const LoopResult& loop) const {
  char line[400];
  const double fall_s = earliest(fell_at_s_, collapsed_at_s_);
  if (!std::isnan(link_down_at_s_) && !(fall_s < link_down_at_s_)) {
    // The fall that follows a dead link is the controller's safe state, not the robot's doing.
    s.outcome = Outcome::kFault;
    std::snprintf(line, sizeof line,
                  "the back-end reported a fault at t = %.3f s, link_ok false: the controller "
                  "went to its safe state",
                  link_down_at_s_);
  } else if (!std::isnan(fall_s) && fell_at_s_ == fall_s &&
             (fall_fault_flags_ & kFaultControllerFailed) != 0) {
    s.outcome = Outcome::kFault;
    std::snprintf(line, sizeof line,
                  "the controller failed at t = %.3f s (fault_flags 0x%x) and went to its safe "
                  "state",
                  fell_at_s_, static_cast<unsigned>(fall_fault_flags_));
  } else if (!std::isnan(fall_s) && fell_at_s_ == fall_s) {
    s.outcome = Outcome::kFell;
    std::snprintf(line, sizeof line, "the controller fell at t = %.3f s, fault_flags 0x%x",
                  fell_at_s_, static_cast<unsigned>(fall_fault_flags_));
  } else if (!std::isnan(fall_s)) {
    s.outcome = Outcome::kFell;
    std::snprintf(line, sizeof line,
                  "ground truth: the robot collapsed at t = %.3f s, before the controller "
                  "fell",
                  collapsed_at_s_);
  } else if (loop.end == LoopEnd::kStopRequested) {
    const bool fault = loop.stop_kind == StopKind::kFault;
    s.outcome = fault ? Outcome::kFault : Outcome::kInterrupted;
    const std::string_view why = !loop.stop_reason.empty() ? std::string_view(loop.stop_reason)
                                 : fault                   ? "a stop source reported a fault"
                                                           : "stopped by the operator";
    std::snprintf(line, sizeof line, "%.*s, at t = %.3f s", static_cast<int>(why.size()),
                  why.data(), loop.time_s);
  } else {
    s.outcome = Outcome::kWalked;
    const std::string_view state = name(static_cast<WalkState>(final_state_));
    std::snprintf(line, sizeof line, "ran its %.1f s; final state %.*s", s.duration_s,
                  static_cast<int>(state.size()), state.data());
  }
  s.outcome_reason = line;
  s.fell = s.outcome == Outcome::kFell;
}

double MetricsAccumulator::mean_speed(double from_s, double to_s) const {
  const auto a = std::lower_bound(trace_.begin(), trace_.end(), from_s - 1e-9,
                                  [](const Sample& smp, double t) { return smp.t < t; });
  if (a == trace_.end()) return kNaN;
  const Sample* b = &now_;
  if (to_s < now_.t - 1e-9) {
    const auto after = std::upper_bound(trace_.begin(), trace_.end(), to_s + 1e-9,
                                        [](double t, const Sample& smp) { return t < smp.t; });
    if (after == trace_.begin()) return kNaN;
    b = &*(after - 1);
  }
  if (!(b->t > a->t)) return kNaN;
  return (b->x - a->x) / (b->t - a->t);
}

void MetricsAccumulator::fill_faults(Summary& s, const FaultReport& r) const {
  constexpr double kTol = 1e-9;
  FaultTrial& f = s.faults;
  s.has_faults = true;
  f.scheduled = r.scheduled;
  f.injected = r.injected;
  f.type = std::string(r.type);
  f.start_s = r.start_s;
  f.end_s = r.end_s;
  f.detectable_s = r.detectable_s;
  f.safe_state_s = r.safe_state_s;
  if (std::isfinite(r.safe_state_s) && std::isfinite(r.detectable_s)) {
    f.safe_state_latency_s = r.safe_state_s - r.detectable_s;
  }
  char line[400];
  const auto at_or_after_start = [&](double t) { return t + kTol >= r.start_s; };
  // Who noticed first, at or after the fault's start: the host's checks, the motor controller's
  // watchdog, or the controller going to its own safe state.
  const auto consider = [&](double t, const char* who, const std::string& why) {
    if (std::isnan(t) || !at_or_after_start(t)) return;
    if (std::isnan(f.detected_s) || t < f.detected_s) {
      f.detected_s = t;
      f.detected_by = who;
      f.reason = why;
    }
  };
  consider(r.host_detected_s, "host", r.host_reason);
  consider(r.firmware_detected_s, "motor_controller", r.firmware_reason);
  if (!std::isnan(fell_at_s_)) {
    std::snprintf(line, sizeof line, "the controller went to its safe state, fault_flags 0x%x",
                  static_cast<unsigned>(fall_fault_flags_));
    consider(fell_at_s_, "controller", line);
  }
  const double before_start =
      earliest(earliest(fell_at_s_, collapsed_at_s_),
               earliest(link_down_at_s_, earliest(r.host_detected_s, r.firmware_detected_s)));
  const auto verdict = [&](FaultHandling h, const char* why) {
    f.handled = h;
    f.handled_reason = why;
  };
  if (f.injected == 0 || std::isnan(r.start_s)) {
    std::snprintf(line, sizeof line, "the run ended at t = %.3f s, before the fault's start",
                  s.duration_s);
    verdict(FaultHandling::kNotJudged, line);
    return;
  }
  if (!std::isnan(before_start) && !at_or_after_start(before_start)) {
    std::snprintf(line, sizeof line,
                  "the run had failed at t = %.3f s, before the fault started (%s)", before_start,
                  s.outcome_reason.c_str());
    verdict(FaultHandling::kNotJudged, line);
    return;
  }
  if (std::isfinite(f.safe_state_latency_s) &&
      f.safe_state_latency_s <= kSafeStateDeadline_s + kTol) {
    std::snprintf(line, sizeof line,
                  "every motor damped or braked %.1f ms after the fault was detectable (within "
                  "%.0f ms)",
                  f.safe_state_latency_s * 1e3, kSafeStateDeadline_s * 1e3);
    verdict(FaultHandling::kSafeState, line);
    return;
  }
  if (std::isfinite(f.safe_state_s)) {
    if (std::isfinite(f.safe_state_latency_s)) {
      std::snprintf(line, sizeof line,
                    "the motors reached the safe state %.1f ms after the fault was detectable, "
                    "later than %.0f ms (%s)",
                    f.safe_state_latency_s * 1e3, kSafeStateDeadline_s * 1e3,
                    s.outcome_reason.c_str());
    } else {
      std::snprintf(line, sizeof line,
                    "the motors reached the safe state at t = %.3f s, though the fault never "
                    "changed what the stack saw (%s)",
                    f.safe_state_s, s.outcome_reason.c_str());
    }
    verdict(FaultHandling::kUnhandled, line);
    return;
  }
  if (s.outcome != Outcome::kWalked) {
    std::snprintf(line, sizeof line, "never reached the safe state: %s", s.outcome_reason.c_str());
    verdict(FaultHandling::kUnhandled, line);
    return;
  }
  // Walked on: judged by its speed once the fault is over (a fault that lasts to the end: from its
  // start, with the fault acting).
  const double from = std::isfinite(r.end_s) ? std::max(r.end_s, r.start_s) : r.start_s;
  const double to = std::min(from + kRecoveryWindow_s, now_.t);
  if (!measured(fields_.boom) || !have_diag_) {
    verdict(FaultHandling::kNotJudged,
            "walked on; the back-end measures no boom speed to judge it");
    return;
  }
  // The last cycle is one period short of the run's end: a window to the end counts as whole.
  if (to - from + dt_s_ < kRecoveryWindowMin_s - kTol) {
    std::snprintf(line, sizeof line,
                  "walked on, but the run ended %.2f s after the fault, less than the %.0f s a "
                  "recovery is judged over",
                  std::max(0.0, now_.t - from), kRecoveryWindowMin_s);
    verdict(FaultHandling::kNotJudged, line);
    return;
  }
  f.recovery_window_start_s = from;
  f.recovery_window_end_s = to;
  f.recovery_speed_error_mps = std::abs(mean_speed(from, to) - v_des_);
  if (std::isnan(f.recovery_speed_error_mps)) {
    verdict(FaultHandling::kNotJudged, "walked on; no boom speed over the recovery window");
    return;
  }
  const bool tracked = f.recovery_speed_error_mps <= kRecoverySpeedBound_mps;
  std::snprintf(line, sizeof line,
                "walked on: mean speed %.3f m/s off the desired over %.1f s after the fault (bound "
                "%.2f m/s)",
                f.recovery_speed_error_mps, to - from, kRecoverySpeedBound_mps);
  verdict(tracked ? FaultHandling::kRecovered : FaultHandling::kUnhandled, line);
}

Summary MetricsAccumulator::finish(double duration_s, double wall_time_s, const LoopResult& loop,
                                   const FaultReport* faults) const {
  Summary s;
  s.fault_flags = faults_;
  s.final_state = final_state_;
  s.duration_s = duration_s;
  s.steps = last_steps_;
  s.velocity_desired_mps = v_des_;
  s.wall_time_s = wall_time_s;
  s.real_time_factor = wall_time_s > 0.0 ? duration_s / wall_time_s : 0.0;
  for (std::size_t i = 0; i < output_names_.size(); ++i) {
    s.output_rms.emplace_back(output_names_[i],
                              walking_cycles_ > 0 ? std::sqrt(out_sq_[i] / walking_cycles_) : 0.0);
  }
  if (ik_error_index_ >= 0) {
    s.ik_error_rms = walking_cycles_ > 0 ? std::sqrt(ik_sq_ / walking_cycles_) : 0.0;
  }
  s.ik_failures = ik_ok_index_ >= 0 ? ik_failures_ : -1;
  s.joint_error_rms_rad = walking_cycles_ > 0 ? std::sqrt(joint_sq_ / walking_cycles_) : 0.0;
  s.electrical = electrical_;
  s.mechanical = mechanical_;
  if (mechanical_ != Provenance::kAbsent) s.peak_torque_Nm = peak_tau_;
  if (have_diag_ && measured(fields_.voltage) && diag_cycles_ > 0) {
    s.voltage_saturation_fraction =
        static_cast<double>(saturated_cycles_) / static_cast<double>(diag_cycles_);
  }
  fill_summary_windows(s, duration_s);
  fill_outcome(s, loop);
  if (faults != nullptr) {
    attribute_backend_fault(s, loop, faults->host_reason);
    if (faults->scheduled > 0) fill_faults(s, *faults);
  }
  return s;
}

}  // namespace stride::runtime
