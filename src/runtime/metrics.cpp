#include "runtime/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stride::runtime {

MetricsAccumulator::MetricsAccumulator(const MetricsSetup& setup)
    : mass_kg_(setup.total_mass_kg),
      v_limit_V_(setup.voltage_limit_V),
      dt_s_(setup.control_period_s),
      gravity_mps2_(setup.gravity_mps2) {
  base_x_.reserve(1 << 16);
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
  ++cycles_;
  final_state_ = static_cast<int>(st.walk_state);
  v_des_ = st.velocity_desired_mps;
  if (st.walk_state == WalkState::kFallen) {
    fell_ = true;
    faults_ |= st.fault_flags;
  }
  if (st.steps > last_steps_) {
    steps_.emplace_back(obs.time_s, st.last_step_length_m);
    last_steps_ = st.steps;
  }
  if (st.walk_state == WalkState::kWalking) {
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
    ++ik_cycles_;
    const double ik_error = value(ik_error_index_);
    ik_sq_ += ik_error * ik_error;
    if (ik_ok_index_ >= 0 && value(ik_ok_index_) == 0.0) ++ik_failures_;
  }
  if (diag != nullptr) {
    push_start_s_ = diag->push_start_s;
    fell_ |= diag->collapsed;
    bool saturated = false;
    for (int j = 0; j < kNumJoints; ++j) {
      energy_J_ += std::max(0.0, diag->voltage_V[j] * diag->current_A[j]) * dt_s_;
      mech_J_ += std::max(0.0, diag->torque_Nm[j] * diag->qd_radps[j]) * dt_s_;
      peak_tau_ = std::max(peak_tau_, std::abs(diag->torque_Nm[j]));
      saturated |= std::abs(diag->voltage_V[j]) >= v_limit_V_ * 0.999;
    }
    saturated_cycles_ += saturated;
    if (!have_x0_) {
      x0_ = diag->base_x_m;
      have_x0_ = true;
    }
    x_last_ = diag->base_x_m;
    // 100 Hz is plenty for a mean over seconds and keeps the trace small.
    if (base_x_.empty() || obs.time_s - base_x_.back().t >= 0.01 - 1e-12) {
      base_x_.push_back({obs.time_s, diag->base_x_m, diag->com_xd_mps,
                         diag->foot_xd_mps[static_cast<int>(st.stance)], energy_J_, mech_J_,
                         st.walk_state == WalkState::kWalking});
    }
  }
}

Summary MetricsAccumulator::finish(double duration_s, double wall_time_s) const {
  const double push_start_s = push_start_s_;
  Summary s;
  s.fell = fell_;
  s.fault_flags = faults_;
  s.final_state = final_state_;
  s.duration_s = duration_s;
  s.steps = last_steps_;
  s.velocity_desired_mps = v_des_;
  s.wall_time_s = wall_time_s;
  s.real_time_factor = wall_time_s > 0.0 ? duration_s / wall_time_s : 0.0;
  const double t_half = duration_s / 2.0;
  if (base_x_.size() >= 2) {
    std::size_t i0 = 0;
    while (i0 + 1 < base_x_.size() && base_x_[i0].t < t_half) ++i0;
    const auto& a = base_x_[i0];
    const auto& b = base_x_.back();
    if (b.t > a.t) s.mean_velocity_mps = (b.x - a.x) / (b.t - a.t);
  }
  s.velocity_error_mps = std::abs(s.mean_velocity_mps - v_des_);
  double sum = 0.0;
  int n = 0;
  for (const auto& [t, u] : steps_) {
    if (t >= t_half) {
      sum += u;
      ++n;
    }
  }
  s.step_length_mean_m = n > 0 ? sum / n : 0.0;
  for (std::size_t i = 0; i < output_names_.size(); ++i) {
    s.output_rms.emplace_back(output_names_[i],
                              walking_cycles_ > 0 ? std::sqrt(out_sq_[i] / walking_cycles_) : 0.0);
  }
  if (ik_error_index_ >= 0) s.ik_error_rms = ik_cycles_ > 0 ? std::sqrt(ik_sq_ / ik_cycles_) : 0.0;
  s.ik_failures = ik_ok_index_ >= 0 ? ik_failures_ : -1;
  s.joint_error_rms_rad = walking_cycles_ > 0 ? std::sqrt(joint_sq_ / walking_cycles_) : 0.0;
  s.energy_J = energy_J_;
  s.distance_m = std::abs(x_last_ - x0_);
  s.peak_torque_Nm = peak_tau_;

  // Last-half statistics from the 100 Hz samples.
  if (base_x_.size() >= 2) {
    std::size_t i0 = 0;
    while (i0 + 1 < base_x_.size() && base_x_[i0].t < t_half) ++i0;
    const Sample& a = base_x_[i0];
    const Sample& b = base_x_.back();
    double sum = 0.0, sum_sq = 0.0, slip_sq = 0.0;
    long n = 0, n_walk = 0;
    for (std::size_t i = i0; i < base_x_.size(); ++i) {
      sum += base_x_[i].com_xd;
      sum_sq += base_x_[i].com_xd * base_x_[i].com_xd;
      ++n;
      if (base_x_[i].walking) {
        slip_sq += base_x_[i].foot_xd * base_x_[i].foot_xd;
        ++n_walk;
      }
    }
    s.com_velocity_mean_mps = n > 0 ? sum / n : 0.0;
    s.com_velocity_std_mps =
        n > 1 ? std::sqrt(
                    std::max(0.0, sum_sq / n - s.com_velocity_mean_mps * s.com_velocity_mean_mps))
              : 0.0;
    s.stance_slip_rms_mps = n_walk > 0 ? std::sqrt(slip_sq / n_walk) : 0.0;
    const double window_s = b.t - a.t;
    const double distance = std::abs(b.x - a.x);
    s.power_mean_W = window_s > 0.0 ? (b.e_el - a.e_el) / window_s : 0.0;
    // COT of steady walking (last half); NaN when the robot steps in place.
    s.cot = distance > 0.02 ? (b.e_el - a.e_el) / (mass_kg_ * gravity_mps2_ * distance)
                            : std::numeric_limits<double>::quiet_NaN();
    s.cot_mechanical = distance > 0.02
                           ? (b.e_mech - a.e_mech) / (mass_kg_ * gravity_mps2_ * distance)
                           : std::numeric_limits<double>::quiet_NaN();
  }

  if (push_start_s >= 0.0 && std::isfinite(push_start_s)) {
    // Each step's mean forward speed from the boom-axis position at consecutive touchdowns.
    auto x_at = [&](double t) {
      auto it = std::lower_bound(base_x_.begin(), base_x_.end(), t,
                                 [](const Sample& smp, double tt) { return smp.t < tt; });
      if (it == base_x_.end()) return base_x_.back().x;
      return it->x;
    };
    double before = 0.0, after = 0.0, step_after = 0.0;
    int n_before = 0, n_after = 0;
    const double after_from = duration_s - 5.0;
    for (std::size_t k = 1; k < steps_.size(); ++k) {
      const double t0 = steps_[k - 1].first, t1 = steps_[k].first;
      if (t1 <= t0) continue;
      const double v = (x_at(t1) - x_at(t0)) / (t1 - t0);
      if (t1 >= push_start_s - 3.0 && t1 < push_start_s) {
        before += std::abs(v - v_des_);
        ++n_before;
      }
      if (t1 >= after_from) {
        after += std::abs(v - v_des_);
        step_after += steps_[k].second;
        ++n_after;
      }
    }
    s.has_push = true;
    s.push_start_s = push_start_s;
    s.push_velocity_error_before_mps =
        n_before > 0 ? before / n_before : std::numeric_limits<double>::quiet_NaN();
    s.push_velocity_error_after_mps =
        n_after > 0 ? after / n_after : std::numeric_limits<double>::quiet_NaN();
    s.push_step_length_mean_after_m =
        n_after > 0 ? step_after / n_after : std::numeric_limits<double>::quiet_NaN();
  }
  s.voltage_saturation_fraction =
      cycles_ > 0 ? static_cast<double>(saturated_cycles_) / static_cast<double>(cycles_) : 0.0;
  return s;
}

}  // namespace stride::runtime
