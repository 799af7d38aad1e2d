#include "bench/bench_measure.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

#include "bench/bench_log.hpp"
#include "builtin/builtin.hpp"
#include "sim/mujoco_backend.hpp"
#include "sim/mujoco_loader.hpp"
#include "sim/register_backend.hpp"

namespace stride::bench {
namespace {

using Clock = std::chrono::steady_clock;

// Simulated time the gait gets after the first step before anything is timed: the desired speed
// ramps up from zero over the first steps (0.2 m/s at 0.5 m/s^2 is 0.4 s), so the timed window
// sees the steady gait, not the start transient.
constexpr double kSettleWalkingS = 1.0;
// The start sequence (held, lowered, released, standing) takes about 1.2 s in the shipped
// scenarios; a scenario that has not stepped by this time is not one the bench can measure.
constexpr double kMaxStartS = 10.0;

std::int64_t elapsed_ns(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(b - a).count();
}

// Nearest-rank percentile (q in [0, 1]) of a sorted, non-empty sample.
double percentile_sorted(const std::vector<double>& sorted, double q) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(q * n)));
  return sorted[std::min(rank, sorted.size()) - 1];
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

CallTimes call_times(const std::vector<std::int64_t>& ns) {
  std::vector<double> s(ns.begin(), ns.end());
  std::sort(s.begin(), s.end());
  return {median(s), percentile_sorted(s, 0.90), percentile_sorted(s, 0.99), s.back()};
}

CallTimes median_of(const std::vector<CallTimes>& reps) {
  std::vector<double> m, p90, p99, mx;
  for (const auto& r : reps) {
    m.push_back(r.median_ns);
    p90.push_back(r.p90_ns);
    p99.push_back(r.p99_ns);
    mx.push_back(r.max_ns);
  }
  return {median(m), median(p90), median(p99), median(mx)};
}

bool same_command(const JointCommand& a, const JointCommand& b) {
  return a.mode == b.mode && a.q_des_rad == b.q_des_rad && a.qd_des_radps == b.qd_des_radps &&
         a.kp_Nm_per_rad == b.kp_Nm_per_rad && a.kd_Nms_per_rad == b.kd_Nms_per_rad &&
         a.tau_ff_Nm == b.tau_ff_Nm;
}

bool is_walking(const Controller& c) { return c.state().walk_state == WalkState::kWalking; }

// The scenario's controller, as `stride sim` builds it (any registered type).
std::unique_ptr<Controller> make_controller(const runtime::Scenario& s) {
  return builtin::make_controller(builtin::make_registry(), s);
}

// Index of a telemetry value by name (-1: the controller has none).
int telemetry_index(const Controller& c, std::string_view name) {
  const auto names = c.telemetry_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

// One closed-loop run of the scenario: backend and controller built exactly as `stride sim`
// builds them, so every run with the same seed is the same run.
struct LiveRun {
  explicit LiveRun(const runtime::Scenario& s)
      : backend_ptr(sim::make_mujoco_backend(builtin::backend_context(s))),
        controller_ptr(make_controller(s)),
        backend(*backend_ptr),
        controller(*controller_ptr) {
    obs = backend.read();
    controller.reset(obs);
  }

  // One read -> update -> write cycle; leaves the next observation in obs.
  JointCommand cycle() {
    const JointCommand cmd = controller.update(obs);
    backend.write(cmd);
    obs = backend.read();
    return cmd;
  }

  // Runs untimed cycles until the controller has walked kSettleWalkingS. `each(obs, cmd)` sees
  // every cycle (the recording run keeps them).
  template <typename Each>
  void warm_up(Each&& each) {
    double walking_since_s = -1.0;
    while (true) {
      if (walking_since_s < 0.0 && is_walking(controller)) walking_since_s = obs.time_s;
      if (walking_since_s >= 0.0 && obs.time_s - walking_since_s >= kSettleWalkingS - 1e-9) break;
      if (walking_since_s < 0.0 && obs.time_s > kMaxStartS) {
        throw BenchWalkError("the controller did not start walking within " +
                             std::to_string(kMaxStartS) + " s of simulated time");
      }
      const Observation o = obs;
      const JointCommand cmd = cycle();
      each(o, cmd);
      if (controller.state().walk_state == WalkState::kFallen) {
        throw BenchWalkError(
            "the robot fell during the warm-up at t = " + std::to_string(obs.time_s) + " s");
      }
    }
  }

  std::unique_ptr<sim::MujocoBackend> backend_ptr;
  std::unique_ptr<Controller> controller_ptr;
  sim::MujocoBackend& backend;
  Controller& controller;
  Observation obs;
};

void require_walked(long not_walking_cycles, const char* what) {
  if (not_walking_cycles > 0) {
    throw BenchWalkError(std::string(what) + ": the controller left the walking state in " +
                         std::to_string(not_walking_cycles) +
                         " timed cycles (fell?); the numbers would not describe walking");
  }
}

// The physics state at the start of every timed cycle and the motor voltages of its last physics
// step: what bare mj_step needs to redo the walk's own physics (same states, same contacts).
class PhysicsTrace {
 public:
  void reserve(const mjModel* m, long cycles) {
    stride_ = 1 + 2 * m->nv + m->nq + m->na + m->nu;
    values_.reserve(static_cast<std::size_t>(cycles) * stride_);
  }
  // Called before a cycle's physics (state) ...
  void push_state(const mjModel* m, const mjData* d) {
    values_.push_back(d->time);
    values_.insert(values_.end(), d->qpos, d->qpos + m->nq);
    values_.insert(values_.end(), d->qvel, d->qvel + m->nv);
    values_.insert(values_.end(), d->act, d->act + m->na);
    values_.insert(values_.end(), d->qacc_warmstart, d->qacc_warmstart + m->nv);
  }
  // ... and after it (the servo's last voltages).
  void push_ctrl(const mjModel* m, const mjData* d) {
    values_.insert(values_.end(), d->ctrl, d->ctrl + m->nu);
  }
  std::size_t cycles() const { return stride_ == 0 ? 0 : values_.size() / stride_; }
  // Puts cycle k's start state and voltages into d.
  void restore(const mjModel* m, std::size_t k, mjData* d) const {
    const double* v = values_.data() + k * stride_;
    d->time = *v++;
    v = std::copy_n(v, m->nq, d->qpos);
    v = std::copy_n(v, m->nv, d->qvel);
    v = std::copy_n(v, m->na, d->act);
    v = std::copy_n(v, m->nv, d->qacc_warmstart);
    std::copy_n(v, m->nu, d->ctrl);
  }

 private:
  std::size_t stride_ = 0;
  std::vector<double> values_;
};

// The observations (and the live commands) of a whole walk from its first cycle, so a fresh
// controller fed the same sequence passes through exactly the same states.
struct Recording {
  std::vector<Observation> observations;
  std::vector<JointCommand> commands;
  std::size_t first_timed = 0;  // index of the first cycle of the timed window
  std::vector<std::int64_t> live_update_ns;
  PhysicsTrace physics;  // of the timed window
};

Recording record_walk(const runtime::Scenario& s, long timed_cycles) {
  LiveRun run(s);
  Recording rec;
  // Pre-reserved so that no reallocation happens inside the timed window.
  const auto capacity = static_cast<std::size_t>(
      (kMaxStartS + kSettleWalkingS) * s.control_rate_hz + static_cast<double>(timed_cycles) + 16);
  rec.observations.reserve(capacity);
  rec.commands.reserve(capacity);
  rec.live_update_ns.reserve(static_cast<std::size_t>(timed_cycles));
  run.warm_up([&](const Observation& o, const JointCommand& c) {
    rec.observations.push_back(o);
    rec.commands.push_back(c);
  });
  rec.first_timed = rec.observations.size();
  const mjModel* m = run.backend.model();
  rec.physics.reserve(m, timed_cycles);
  long not_walking = 0;
  for (long i = 0; i < timed_cycles; ++i) {
    rec.observations.push_back(run.obs);
    rec.physics.push_state(m, run.backend.data());
    const auto t0 = Clock::now();
    const JointCommand cmd = run.controller.update(run.obs);
    const auto t1 = Clock::now();
    rec.live_update_ns.push_back(elapsed_ns(t0, t1));
    rec.commands.push_back(cmd);
    if (!is_walking(run.controller)) ++not_walking;
    run.backend.write(cmd);
    rec.physics.push_ctrl(m, run.backend.data());
    run.obs = run.backend.read();
  }
  require_walked(not_walking, "recording run");
  return rec;
}

struct ReplayRep {
  CallTimes times;
  bool matches = true;
  double ik_iterations_mean = 0.0;
};

// A fresh controller replays the recorded walk: the cycles before the window untimed (to bring
// it into the live run's state), then update() alone timed on each walking observation.
ReplayRep replay(const runtime::Scenario& s, const Recording& rec, std::vector<std::int64_t>& ns) {
  const std::unique_ptr<Controller> controller = make_controller(s);
  Controller& c = *controller;
  const int ik_iterations = telemetry_index(c, "ik_iterations");
  c.reset(rec.observations.front());
  for (std::size_t i = 0; i < rec.first_timed; ++i) c.update(rec.observations[i]);
  ns.clear();
  ReplayRep out;
  long ik_sum = 0;
  long not_walking = 0;
  for (std::size_t i = rec.first_timed; i < rec.observations.size(); ++i) {
    const auto t0 = Clock::now();
    const JointCommand cmd = c.update(rec.observations[i]);
    const auto t1 = Clock::now();
    ns.push_back(elapsed_ns(t0, t1));
    out.matches = out.matches && same_command(cmd, rec.commands[i]);
    if (ik_iterations >= 0) ik_sum += std::lround(c.telemetry()[ik_iterations]);
    if (!is_walking(c)) ++not_walking;
  }
  require_walked(not_walking, "replay");
  out.times = call_times(ns);
  out.ik_iterations_mean = ik_iterations >= 0
                               ? static_cast<double>(ik_sum) / static_cast<double>(ns.size())
                               : std::nan("");
  return out;
}

struct LoopRep {
  double closed_loop_steps_per_s = 0.0;
  double raw_steps_per_s = 0.0;
  double real_time_factor = 0.0;
  double closed_loop_contacts_mean = 0.0;
  double raw_contacts_mean = 0.0;
  double replay_steps_per_s = 0.0;
  double replay_contacts_mean = 0.0;
  double warmup_sim_s = 0.0;
  int substeps = 0;
};

// The whole closed loop over the timed window, then bare mj_step from the state the window
// started in, for as many physics steps, with zero control (the motors' back-EMF damping stays,
// it is part of the model) and no applied forces.
//
// Then bare mj_step on the walk's own physics: each recorded cycle's start state restored and
// stepped substeps() times with that cycle's last voltages. The restore (about 30 doubles) is
// inside the timing; it is tiny next to a physics step.
LoopRep closed_loop_and_raw(const runtime::Scenario& s, const PhysicsTrace& trace,
                            long timed_cycles) {
  LiveRun run(s);
  run.warm_up([](const Observation&, const JointCommand&) {});
  const mjModel* m = run.backend.model();
  sim::MjDataPtr raw = sim::make_data(m);
  mj_copyData(raw.get(), m, run.backend.data());
  for (int i = 0; i < m->nu; ++i) raw->ctrl[i] = 0.0;
  for (int i = 0; i < m->nv; ++i) raw->qfrc_applied[i] = 0.0;
  for (int i = 0; i < 6 * m->nbody; ++i) raw->xfrc_applied[i] = 0.0;

  LoopRep out;
  out.warmup_sim_s = run.obs.time_s;
  out.substeps = run.backend.substeps();
  const double sim_t0_s = run.obs.time_s;
  long contacts = 0;  // one int load per cycle: noise next to a cycle's physics
  long not_walking = 0;
  const auto t0 = Clock::now();
  for (long i = 0; i < timed_cycles; ++i) {
    run.cycle();
    contacts += run.backend.data()->ncon;
    not_walking += is_walking(run.controller) ? 0 : 1;
  }
  const auto t1 = Clock::now();
  require_walked(not_walking, "closed loop");
  const double wall_s = 1e-9 * static_cast<double>(elapsed_ns(t0, t1));
  const long steps = timed_cycles * run.backend.substeps();
  out.closed_loop_steps_per_s = static_cast<double>(steps) / wall_s;
  out.real_time_factor = (run.obs.time_s - sim_t0_s) / wall_s;
  out.closed_loop_contacts_mean = static_cast<double>(contacts) / static_cast<double>(timed_cycles);

  long raw_contacts = 0;
  const auto r0 = Clock::now();
  for (long i = 0; i < steps; ++i) {
    mj_step(m, raw.get());
    raw_contacts += raw->ncon;
  }
  const auto r1 = Clock::now();
  out.raw_steps_per_s =
      static_cast<double>(steps) / (1e-9 * static_cast<double>(elapsed_ns(r0, r1)));
  out.raw_contacts_mean = static_cast<double>(raw_contacts) / static_cast<double>(steps);

  sim::MjDataPtr replay = sim::make_data(m);
  const int substeps = run.backend.substeps();
  long replay_contacts = 0;
  const auto p0 = Clock::now();
  for (std::size_t k = 0; k < trace.cycles(); ++k) {
    trace.restore(m, k, replay.get());
    for (int i = 0; i < substeps; ++i) {
      mj_step(m, replay.get());
      replay_contacts += replay->ncon;
    }
  }
  const auto p1 = Clock::now();
  const auto replay_steps = static_cast<double>(trace.cycles() * substeps);
  out.replay_steps_per_s = replay_steps / (1e-9 * static_cast<double>(elapsed_ns(p0, p1)));
  out.replay_contacts_mean = static_cast<double>(replay_contacts) / replay_steps;
  return out;
}

double timer_overhead_ns() {
  constexpr int kSamples = 10001;
  std::vector<double> d;
  d.reserve(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    const auto a = Clock::now();
    const auto b = Clock::now();
    d.push_back(static_cast<double>(elapsed_ns(a, b)));
  }
  return median(std::move(d));
}

}  // namespace

BenchResult run_bench(const runtime::Scenario& s, const BenchSettings& settings) {
  BenchResult r;
  r.control_rate_hz = s.control_rate_hz;
  r.timed_cycles = std::max(1L, std::lround(settings.seconds * s.control_rate_hz));
  r.timer_overhead_ns = timer_overhead_ns();

  // Controller tick: one recorded walk, replayed repetitions + 1 times (the first is warm-up).
  const Recording rec = record_walk(s, r.timed_cycles);
  r.update_live = call_times(rec.live_update_ns);
  std::vector<std::int64_t> ns;
  ns.reserve(static_cast<std::size_t>(r.timed_cycles));
  std::vector<CallTimes> update_reps;
  std::vector<double> ik_reps;
  for (int k = 0; k <= settings.repetitions; ++k) {
    const ReplayRep rep = replay(s, rec, ns);
    r.replay_matches_live = r.replay_matches_live && rep.matches;
    if (k == 0) continue;
    update_reps.push_back(rep.times);
    ik_reps.push_back(rep.ik_iterations_mean);
    r.per_rep_update_median_ns.push_back(rep.times.median_ns);
  }
  r.update = median_of(update_reps);
  r.ik_iterations_mean = median(ik_reps);

  // Closed loop and raw mj_step, paired within each repetition (the first is warm-up).
  std::vector<double> ratio, rtf, contacts, raw_contacts, replay_ratio, replay_contacts;
  for (int k = 0; k <= settings.repetitions; ++k) {
    const LoopRep rep = closed_loop_and_raw(s, rec.physics, r.timed_cycles);
    r.warmup_sim_s = rep.warmup_sim_s;
    r.physics_steps_per_cycle = rep.substeps;
    if (k == 0) continue;
    r.per_rep_closed_loop_steps_per_s.push_back(rep.closed_loop_steps_per_s);
    r.per_rep_raw_steps_per_s.push_back(rep.raw_steps_per_s);
    ratio.push_back(rep.raw_steps_per_s / rep.closed_loop_steps_per_s);
    rtf.push_back(rep.real_time_factor);
    contacts.push_back(rep.closed_loop_contacts_mean);
    raw_contacts.push_back(rep.raw_contacts_mean);
    r.per_rep_replay_steps_per_s.push_back(rep.replay_steps_per_s);
    replay_ratio.push_back(rep.replay_steps_per_s / rep.closed_loop_steps_per_s);
    replay_contacts.push_back(rep.replay_contacts_mean);
  }
  r.closed_loop_steps_per_s = median(r.per_rep_closed_loop_steps_per_s);
  r.raw_steps_per_s = median(r.per_rep_raw_steps_per_s);
  r.raw_over_closed_loop = median(ratio);
  r.real_time_factor = median(rtf);
  r.closed_loop_contacts_mean = median(contacts);
  r.raw_contacts_mean = median(raw_contacts);
  r.replay_steps_per_s = median(r.per_rep_replay_steps_per_s);
  r.replay_over_closed_loop = median(replay_ratio);
  r.replay_contacts_mean = median(replay_contacts);

  const LogCost log = measure_log_cost(s, settings.seconds, settings.repetitions);
  r.log_csv_ns_per_cycle = log.csv_ns_per_cycle;
  r.log_mcap_ns_per_cycle = log.mcap_ns_per_cycle;
  r.log_csv_bytes_per_cycle = log.csv_bytes_per_cycle;
  r.log_mcap_bytes_per_cycle = log.mcap_bytes_per_cycle;
  return r;
}

}  // namespace stride::bench
