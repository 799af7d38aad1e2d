#include "sim/faults.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/sim_params.hpp"

namespace stride::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Cycle times are sums of a fixed step: a fault at 4.0 s must act on the cycle stamped 3.9999...
constexpr double kTimeTolerance_s = 1e-9;
constexpr double kMaxTime_s = 36000.0;

FaultType type_of(const std::string& name) {
  const auto it = std::find(kFaultTypeNames.begin(), kFaultTypeNames.end(), name);
  if (it == kFaultTypeNames.end()) throw std::logic_error("fault type list out of date: " + name);
  return static_cast<FaultType>(it - kFaultTypeNames.begin());
}

int joint_of(const config::Section& d) {
  const std::string j = d.choice("joint", {"right_hip", "right_knee", "left_hip", "left_knee"});
  return static_cast<int>(std::find(kJointNames.begin(), kJointNames.end(), j) -
                          kJointNames.begin());
}

ImuSite imu_of(const config::Section& d) {
  return d.choice("imu", {"pelvis", "boom"}) == "pelvis" ? ImuSite::kPelvis : ImuSite::kBoom;
}

Side foot_of(const config::Section& d) {
  return d.choice("foot", {"right", "left"}) == "right" ? Side::kRight : Side::kLeft;
}

// A duration shorter than a control period would act on no cycle at all.
double duration_of(const config::Section& d, double control_period_s) {
  return d.number("duration_s", control_period_s, kMaxTime_s);
}

// In (0, 1]: a fraction of 0 would be no fault at all, and look like one in the results.
double fraction_of(const config::Section& d) {
  const double f = d.number("fraction", 0.0, 1.0);
  if (!(f > 0.0)) d.fail("fraction", "must be above 0 (0 injects nothing)");
  return f;
}

}  // namespace

std::vector<FaultSpec> parse_faults(const config::Section& sim, double control_period_s) {
  std::vector<FaultSpec> out;
  for (const config::Section& d : sim.list("faults")) {
    FaultSpec f;
    f.type =
        type_of(d.choice("type", {"encoder_glitch", "encoder_lost_counts", "imu_dropout", "imu_nan",
                                  "imu_bias", "contact_stuck", "contact_bounce", "link_loss",
                                  "link_delay", "controller_stall", "controller_dead"}));
    f.start_s = d.number("start_s", 0.0, kMaxTime_s);
    switch (f.type) {
      case FaultType::kEncoderGlitch:
        f.joint = joint_of(d);
        f.counts = d.integer("counts", -100000, 100000);
        if (f.counts == 0) d.fail("counts", "must not be 0 (a jump of 0 counts injects nothing)");
        f.duration_s = 0.0;
        break;
      case FaultType::kEncoderLostCounts:
        f.joint = joint_of(d);
        f.duration_s = duration_of(d, control_period_s);
        f.fraction = fraction_of(d);
        break;
      case FaultType::kImuDropout:
      case FaultType::kImuNan:
        f.imu = imu_of(d);
        f.duration_s = duration_of(d, control_period_s);
        break;
      case FaultType::kImuBias: {
        f.imu = imu_of(d);
        f.duration_s = d.has("duration_s") ? duration_of(d, control_period_s) : kInf;
        f.gyro_bias_radps = d.number_or("gyro_radps", 0.0, -100.0, 100.0);
        if (d.has("accel_mps2")) {
          if (f.imu == ImuSite::kBoom) {
            d.fail("accel_mps2", "the boom IMU's accelerometer is not simulated (gyro_radps only)");
          }
          const std::vector<double> a = d.numbers("accel_mps2", 3, -200.0, 200.0);
          std::copy(a.begin(), a.end(), f.accel_bias_mps2.begin());
        }
        const bool any = f.gyro_bias_radps != 0.0 ||
                         std::any_of(f.accel_bias_mps2.begin(), f.accel_bias_mps2.end(),
                                     [](double b) { return b != 0.0; });
        if (!any) d.fail("gyro_radps", "an imu_bias needs a nonzero gyro_radps or accel_mps2");
        break;
      }
      case FaultType::kContactStuck:
        f.foot = foot_of(d);
        f.duration_s = duration_of(d, control_period_s);
        f.closed = d.choice("state", {"open", "closed"}) == "closed";
        break;
      case FaultType::kContactBounce:
        f.foot = foot_of(d);
        f.duration_s = duration_of(d, control_period_s);
        f.rate_hz = d.number("rate_hz", 0.1, 1000.0);
        f.pulse_s = d.number("pulse_s", 1e-4, 0.1);
        break;
      case FaultType::kLinkLoss:
        f.duration_s = duration_of(d, control_period_s);
        f.fraction = fraction_of(d);
        break;
      case FaultType::kLinkDelay: {
        f.duration_s = duration_of(d, control_period_s);
        const double delay_s = d.number("delay_s", control_period_s, kMaxFaultDelay_s);
        const double cycles = delay_s / control_period_s;
        if (std::abs(cycles - std::round(cycles)) > 1e-6) {
          d.fail("delay_s", "must be a whole number of control periods (" +
                                std::to_string(control_period_s) + " s)");
        }
        f.delay_cycles = static_cast<int>(std::round(cycles));
        break;
      }
      case FaultType::kControllerStall:
        f.duration_s = duration_of(d, control_period_s);
        break;
      case FaultType::kControllerDead:
        f.duration_s = kInf;
        break;
    }
    out.push_back(f);
  }
  return out;
}

int first_fault(const std::vector<FaultSpec>& faults) {
  int first = -1;
  for (int i = 0; i < static_cast<int>(faults.size()); ++i) {
    if (first < 0 || faults[i].start_s < faults[first].start_s) first = i;
  }
  return first;
}

bool acting(const FaultSpec& f, double t_s) {
  return t_s + kTimeTolerance_s >= f.start_s && t_s + kTimeTolerance_s < f.end_s();
}

FaultInjector::FaultInjector(std::vector<FaultSpec> faults, std::uint64_t stream_seed)
    : faults_(std::move(faults)) {
  state_.reserve(faults_.size());
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    State s;
    s.rng.seed(substream_seed(stream_seed, i));
    state_.push_back(s);
    has_encoder_faults_ |= faults_[i].type == FaultType::kEncoderGlitch ||
                           faults_[i].type == FaultType::kEncoderLostCounts;
  }
}

double FaultInjector::uniform(State& s) {
  // From raw 64-bit output: the sequence does not depend on the standard library's distributions.
  return static_cast<double>(s.rng() >> 11) * 0x1.0p-53;
}

void FaultInjector::mark(State& s, double t_s) {
  if (std::isnan(s.detectable_s)) s.detectable_s = t_s;
}

bool FaultInjector::any_acting(double t_s, double period_s) const {
  for (const FaultSpec& f : faults_) {
    if (acting(f, t_s)) return true;
    if (f.duration_s == 0.0 && t_s + kTimeTolerance_s >= f.start_s && t_s < f.start_s + period_s) {
      return true;
    }
  }
  return false;
}

std::int32_t FaultInjector::encoder_error(int joint, double t_s, std::int32_t true_counts) {
  const std::size_t j = static_cast<std::size_t>(joint);
  const std::int32_t moved = have_last_counts_[j] ? true_counts - last_true_counts_[j] : 0;
  last_true_counts_[j] = true_counts;
  have_last_counts_[j] = true;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (f.joint != joint) continue;
    State& s = state_[i];
    if (f.type == FaultType::kEncoderGlitch && !s.applied && t_s + kTimeTolerance_s >= f.start_s) {
      encoder_error_[j] += f.counts;
      s.applied = true;
      mark(s, t_s);
    } else if (f.type == FaultType::kEncoderLostCounts && acting(f, t_s) && moved != 0) {
      // Each edge the joint crossed since the last sample is missed on its own: a missed edge
      // leaves the counter one count behind in the direction of motion, for good.
      const std::int32_t edges = moved > 0 ? moved : -moved;
      std::int32_t missed = 0;
      for (std::int32_t e = 0; e < edges; ++e) missed += uniform(s) < f.fraction ? 1 : 0;
      if (missed > 0) {
        encoder_error_[j] -= moved > 0 ? missed : -missed;
        mark(s, t_s);
      }
    }
  }
  return encoder_error_[j];
}

bool FaultInjector::imu_read(ImuSite imu, double t_s, double& gyro_radps,
                             std::array<double, 3>* accel_mps2) {
  bool ok = true;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    const bool imu_fault = f.type == FaultType::kImuDropout || f.type == FaultType::kImuNan ||
                           f.type == FaultType::kImuBias;
    if (!imu_fault || f.imu != imu || !acting(f, t_s)) continue;
    mark(state_[i], t_s);
    if (f.type == FaultType::kImuDropout) {
      ok = false;
    } else if (f.type == FaultType::kImuNan) {
      gyro_radps = std::numeric_limits<double>::quiet_NaN();
      if (accel_mps2 != nullptr) accel_mps2->fill(std::numeric_limits<double>::quiet_NaN());
    } else {
      gyro_radps += f.gyro_bias_radps;
      if (accel_mps2 != nullptr) {
        for (std::size_t k = 0; k < 3; ++k) (*accel_mps2)[k] += f.accel_bias_mps2[k];
      }
    }
  }
  return ok;
}

bool FaultInjector::contact_line(Side foot, double t_s, bool line) {
  bool out = line;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    const bool contact = f.type == FaultType::kContactStuck || f.type == FaultType::kContactBounce;
    if (!contact || f.foot != foot || !acting(f, t_s)) continue;
    State& s = state_[i];
    bool level = out;
    if (f.type == FaultType::kContactStuck) {
      level = f.closed;
    } else {
      // Pulses at the wrong level, each (0, pulse_s] long, separated by exponential gaps of mean
      // 1 / rate_hz: a Poisson process of chatter, sampled where the host samples the line.
      const auto gap = [&] { return -std::log(1.0 - uniform(s)) / f.rate_hz; };
      const auto length = [&] { return f.pulse_s * (1.0 - uniform(s)); };
      if (std::isnan(s.pulse_start_s)) {
        s.pulse_start_s = f.start_s + gap();
        s.pulse_end_s = s.pulse_start_s + length();
      }
      while (t_s >= s.pulse_end_s) {
        s.pulse_start_s = s.pulse_end_s + gap();
        s.pulse_end_s = s.pulse_start_s + length();
      }
      if (t_s >= s.pulse_start_s) level = !out;
    }
    if (level != line) mark(s, t_s);
    out = level;
  }
  return out;
}

FaultInjector::Frame FaultInjector::command_frame(double t_s, double due_s) {
  Frame frame;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    State& s = state_[i];
    switch (f.type) {
      case FaultType::kControllerStall:
      case FaultType::kControllerDead:
        if (acting(f, t_s)) {
          frame.sent = false;
          mark(s, due_s);
        }
        break;
      case FaultType::kLinkLoss:
        // One draw per frame in the window, lost or not, so that the sequence of losses does not
        // depend on what the other faults did to the frames before.
        if (acting(f, t_s) && uniform(s) < f.fraction) {
          frame.lost = true;
          mark(s, due_s);
        }
        break;
      case FaultType::kLinkDelay:
        if (acting(f, t_s)) {
          frame.extra_delay_cycles += f.delay_cycles;
          mark(s, due_s);
        }
        break;
      default:
        break;
    }
  }
  return frame;
}

}  // namespace stride::sim
