#include "bench/bench_measure.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "bench/bench_log.hpp"
#include "builtin/builtin.hpp"
#include "runtime/loop.hpp"
#include "runtime/run_folder.hpp"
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

bool is_walking(const ControllerState& state) { return state.walk_state == WalkState::kWalking; }
bool is_walking(const Controller& c) { return is_walking(c.state()); }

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

void require_walking_throughout(long not_walking_cycles, const std::string& what) {
  if (not_walking_cycles > 0) {
    throw BenchWalkError(what + ": the controller left the walking state in " +
                         std::to_string(not_walking_cycles) +
                         " timed cycles (fell?); the numbers would not describe walking");
  }
}

// The controller the loop calls in the recording run: the scenario's own, with each update()
// timed (the live figure: the call inside the closed loop, physics in between, colder caches).
// Two clock reads per cycle and a store; nothing else changes, so the run is the same run.
class TimedController final : public Controller {
 public:
  explicit TimedController(Controller& inner) : inner_(inner) {}
  void reset(const Observation& first) override { inner_.reset(first); }
  JointCommand update(const Observation& obs) override {
    const auto t0 = Clock::now();
    const JointCommand cmd = inner_.update(obs);
    const auto t1 = Clock::now();
    last_update_ns_ = elapsed_ns(t0, t1);
    return cmd;
  }
  void request_stop() override { inner_.request_stop(); }
  const ControllerState& state() const override { return inner_.state(); }
  double velocity_desired_mps() const override { return inner_.velocity_desired_mps(); }
  void set_velocity_desired(double v_mps) override { inner_.set_velocity_desired(v_mps); }
  JointCommand safe_command() const override { return inner_.safe_command(); }
  std::span<const std::string_view> telemetry_names() const override {
    return inner_.telemetry_names();
  }
  std::span<const double> telemetry() const override { return inner_.telemetry(); }

  /// Duration of the latest update() (the cycle a sink is being handed).
  std::int64_t last_update_ns() const { return last_update_ns_; }

 private:
  Controller& inner_;
  std::int64_t last_update_ns_ = 0;
};

// Finds the timed window in a run of the loop and ends the run after it. The window is the
// `timed_cycles` cycles from the first one whose observation comes kSettleWalkingS after the
// controller began walking. A sink sees a cycle after its update() and before its physics, so
// the window's wall time runs from its first record to the record after its last: exactly
// timed_cycles cycles of physics, read, update and record. At the window's start the physics
// state is copied (for bare mj_step from the same state); during it the contacts after each
// cycle's physics and the cycles the controller was not walking are counted. A walk that never
// starts, or falls before the window, ends the loop too; require_walked() reports it after the
// loop (a sink does not throw from write()).
class TimedWindow final : public CycleSink, public StopSource {
 public:
  /// `snapshot` (null: none) gets the physics state the window starts in.
  TimedWindow(const sim::MujocoBackend& backend, long timed_cycles, mjData* snapshot = nullptr)
      : backend_(backend), timed_cycles_(timed_cycles), snapshot_(snapshot) {}

  void write(const CycleRecord& record) override {
    if (over_) return;
    const double t_s = record.obs.time_s;
    if (position_ < 0) {
      // The warm-up: decided on this cycle's observation with the state the previous update()
      // left, i.e. before this cycle's update -- where the window's first update must be.
      if (walking_since_s_ < 0.0 && was_walking_) walking_since_s_ = t_s;
      if (walking_since_s_ >= 0.0 && t_s - walking_since_s_ >= kSettleWalkingS - 1e-9) {
        if (snapshot_ != nullptr) mj_copyData(snapshot_, backend_.model(), backend_.data());
        position_ = 0;
        start_sim_s_ = t_s;
        started_at_ = Clock::now();  // after the copy: not part of the window
      } else {
        if (walking_since_s_ < 0.0 && t_s > kMaxStartS) {
          fail(Failure::kNeverWalked, t_s);
          return;
        }
        was_walking_ = is_walking(record.state);
        if (record.state.walk_state == WalkState::kFallen) fail(Failure::kFellInWarmUp, t_s);
        return;
      }
    } else {
      ++position_;
      contacts_ += backend_.data()->ncon;  // after the previous cycle's physics
      if (position_ == timed_cycles_) {
        ended_at_ = Clock::now();
        end_sim_s_ = t_s;
        over_ = true;
        return;
      }
    }
    if (!is_walking(record.state)) ++not_walking_;
  }
  bool stop_requested() const noexcept override { return over_; }

  /// Where the record just written falls: -1 before the window, 0 .. timed_cycles - 1 inside
  /// it, timed_cycles for the record after it (which ends the window and the loop).
  long position() const { return position_; }
  long timed_cycles() const { return timed_cycles_; }

  /// After the loop: throws BenchWalkError unless the whole window ran with the controller
  /// walking. `what` names the run in the message.
  void require_walked(const std::string& what) const {
    if (failure_ == Failure::kNeverWalked) {
      throw BenchWalkError(what + ": the controller did not start walking within " +
                           std::to_string(kMaxStartS) + " s of simulated time");
    }
    if (failure_ == Failure::kFellInWarmUp) {
      throw BenchWalkError(what + ": the robot fell during the warm-up at t = " +
                           std::to_string(failed_at_s_) + " s");
    }
    require_walking_throughout(not_walking_, what);
    if (position_ < timed_cycles_) {
      throw BenchWalkError(what + ": the run ended after " +
                           std::to_string(std::max(0L, position_)) + " of " +
                           std::to_string(timed_cycles_) +
                           " timed cycles (fell?); the numbers would not describe walking");
    }
  }

  Clock::time_point started_at() const { return started_at_; }
  double wall_s() const { return 1e-9 * static_cast<double>(elapsed_ns(started_at_, ended_at_)); }
  double start_sim_s() const { return start_sim_s_; }
  double sim_s() const { return end_sim_s_ - start_sim_s_; }
  double contacts_mean() const {
    return static_cast<double>(contacts_) / static_cast<double>(timed_cycles_);
  }

 private:
  enum class Failure : std::uint8_t { kNone, kNeverWalked, kFellInWarmUp };
  void fail(Failure failure, double t_s) {
    failure_ = failure;
    failed_at_s_ = t_s;
    over_ = true;
  }

  const sim::MujocoBackend& backend_;
  const long timed_cycles_;
  mjData* const snapshot_;
  double walking_since_s_ = -1.0;
  bool was_walking_ = false;
  long position_ = -1;
  bool over_ = false;
  Failure failure_ = Failure::kNone;
  double failed_at_s_ = 0.0;
  long not_walking_ = 0;
  long contacts_ = 0;  // one int load per cycle: noise next to a cycle's physics
  double start_sim_s_ = 0.0;
  double end_sim_s_ = 0.0;
  Clock::time_point started_at_{};
  Clock::time_point ended_at_{};
};

// One run of the loop (runtime::run_lockstep) ended by `window`: no pacer, no scheduled stop, a
// duration the window always fits in. `sinks` should start with the window (the later ones ask
// it where each record falls).
void run_through_window(const runtime::Scenario& s, Backend& backend, Controller& controller,
                        TimedWindow& window, std::span<CycleSink* const> sinks) {
  const StopSource* const stop_sources[] = {&window};
  runtime::LoopOptions options;
  options.duration_s = kMaxStartS + kSettleWalkingS +
                       static_cast<double>(window.timed_cycles() + 2) / s.control_rate_hz + 1.0;
  options.control_period_s = 1.0 / s.control_rate_hz;
  options.stop_sources = stop_sources;
  runtime::run_lockstep(backend, controller, options, sinks);
}

// The scenario's simulated robot, as `stride sim` builds it (MujocoBackend: the bench reads its
// physics), so every run with the same seed is the same run.
std::unique_ptr<sim::MujocoBackend> make_backend(const runtime::Scenario& s) {
  return sim::make_mujoco_backend(builtin::backend_context(s));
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

// Keeps the recording run's cycles up to the window's end (into storage reserved up front, so
// nothing allocates in the loop): every observation and command, and in the window the live
// update() time and the physics trace. A record is handed over before its cycle's physics, so a
// cycle's start state is read at its own record and its last voltages at the next one.
class WalkRecorder final : public CycleSink {
 public:
  WalkRecorder(const TimedWindow& window, const TimedController& controller,
               const sim::MujocoBackend& backend, Recording& recording)
      : window_(window), controller_(controller), backend_(backend), rec_(recording) {}

  void write(const CycleRecord& record) override {
    const long position = window_.position();
    const mjModel* m = backend_.model();
    const mjData* d = backend_.data();
    if (position >= 1) rec_.physics.push_ctrl(m, d);
    if (position >= window_.timed_cycles()) return;
    if (position == 0) rec_.first_timed = rec_.observations.size();
    rec_.observations.push_back(record.obs);
    rec_.commands.push_back(record.cmd);
    if (position >= 0) {
      rec_.physics.push_state(m, d);
      rec_.live_update_ns.push_back(controller_.last_update_ns());
    }
  }

 private:
  const TimedWindow& window_;
  const TimedController& controller_;
  const sim::MujocoBackend& backend_;
  Recording& rec_;
};

Recording record_walk(const runtime::Scenario& s, long timed_cycles) {
  const std::unique_ptr<sim::MujocoBackend> backend = make_backend(s);
  const std::unique_ptr<Controller> controller = make_controller(s);
  TimedController timed(*controller);
  Recording rec;
  // Pre-reserved so that nothing reallocates inside the loop.
  const auto capacity = static_cast<std::size_t>(
      (kMaxStartS + kSettleWalkingS) * s.control_rate_hz + static_cast<double>(timed_cycles) + 16);
  rec.observations.reserve(capacity);
  rec.commands.reserve(capacity);
  rec.live_update_ns.reserve(static_cast<std::size_t>(timed_cycles));
  rec.physics.reserve(backend->model(), timed_cycles);
  TimedWindow window(*backend, timed_cycles);
  WalkRecorder recorder(window, timed, *backend, rec);
  CycleSink* const sinks[] = {&window, &recorder};
  run_through_window(s, *backend, timed, window, sinks);
  window.require_walked("recording run");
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
  require_walking_throughout(not_walking, "replay");
  out.times = call_times(ns);
  out.ik_iterations_mean = ik_iterations >= 0
                               ? static_cast<double>(ik_sum) / static_cast<double>(ns.size())
                               : std::nan("");
  return out;
}

struct LoopRep {
  double closed_loop_steps_per_s = 0.0;
  double closed_loop_wall_s = 0.0;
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
  const std::unique_ptr<sim::MujocoBackend> backend = make_backend(s);
  const std::unique_ptr<Controller> controller = make_controller(s);
  const mjModel* m = backend->model();
  sim::MjDataPtr raw = sim::make_data(m);
  TimedWindow window(*backend, timed_cycles, raw.get());
  CycleSink* const sinks[] = {&window};
  run_through_window(s, *backend, *controller, window, sinks);
  window.require_walked("closed loop");

  LoopRep out;
  out.warmup_sim_s = window.start_sim_s();
  out.substeps = backend->substeps();
  const long steps = timed_cycles * backend->substeps();
  out.closed_loop_wall_s = window.wall_s();
  out.closed_loop_steps_per_s = static_cast<double>(steps) / out.closed_loop_wall_s;
  out.real_time_factor = window.sim_s() / out.closed_loop_wall_s;
  out.closed_loop_contacts_mean = window.contacts_mean();

  for (int i = 0; i < m->nu; ++i) raw->ctrl[i] = 0.0;
  for (int i = 0; i < m->nv; ++i) raw->qfrc_applied[i] = 0.0;
  for (int i = 0; i < 6 * m->nbody; ++i) raw->xfrc_applied[i] = 0.0;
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
  const int substeps = backend->substeps();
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

// Hands the run folder's logs the timed window's cycles only, so the logged run's time covers
// writing exactly the cycles it times: no backlog of warm-up records left in the ring when the
// window starts.
class WindowCycles final : public CycleSink {
 public:
  WindowCycles(const TimedWindow& window, CycleSink& logs) : window_(window), logs_(logs) {}
  void begin(const TelemetryNames& names) override { logs_.begin(names); }
  void write(const CycleRecord& record) override {
    const long position = window_.position();
    if (position >= 0 && position < window_.timed_cycles()) logs_.write(record);
  }
  void end() override { logs_.end(); }

 private:
  const TimedWindow& window_;
  CycleSink& logs_;
};

// A temporary run folder's directory, removed with everything in it when this goes.
class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(std::filesystem::path path) : path_(std::move(path)) {}
  ~TemporaryDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);  // best effort: a leftover is not worth a throw
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct LoggedRep {
  double steps_per_s = 0.0;
  double wall_s = 0.0;
};

// The same closed loop with a run folder's logs behind it (runtime::RunFolder with its default
// options: cycles.csv and log.mcap with the scenario's log.mcap settings, fed by the writer
// thread through the ring), timed from the window's start until run_lockstep returns: after the
// window the loop ends, the ring is drained and both files are closed -- what a user waits for.
// That end also holds the one cycle that runs after the window (the loop asks its stop sources
// at the top of a cycle): 1/timed_cycles more work, counted against the logs.
LoggedRep closed_loop_logged(const runtime::Scenario& s, long timed_cycles,
                             const std::filesystem::path& dir) {
  const std::unique_ptr<sim::MujocoBackend> backend = make_backend(s);
  const std::unique_ptr<Controller> controller = make_controller(s);
  runtime::RunFolder folder(dir, s);
  TimedWindow window(*backend, timed_cycles);
  WindowCycles logs(window, *folder.sink());
  CycleSink* const sinks[] = {&window, &logs};
  run_through_window(s, *backend, *controller, window, sinks);
  const auto returned = Clock::now();
  window.require_walked("logged closed loop");
  LoggedRep out;
  out.wall_s = 1e-9 * static_cast<double>(elapsed_ns(window.started_at(), returned));
  out.steps_per_s = static_cast<double>(timed_cycles * backend->substeps()) / out.wall_s;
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

  // Closed loop, raw mj_step and the logged closed loop, paired within each repetition (the
  // first is warm-up).
  const TemporaryDirectory run_dir(std::filesystem::temp_directory_path() /
                                   ("stride-bench-run-" + std::to_string(::getpid())));
  std::vector<double> ratio, rtf, contacts, raw_contacts, replay_ratio, replay_contacts;
  std::vector<double> logged_ratio, logging_ns;
  for (int k = 0; k <= settings.repetitions; ++k) {
    const LoopRep rep = closed_loop_and_raw(s, rec.physics, r.timed_cycles);
    const LoggedRep logged = closed_loop_logged(s, r.timed_cycles, run_dir.path());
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
    r.per_rep_closed_loop_logged_steps_per_s.push_back(logged.steps_per_s);
    logged_ratio.push_back(logged.steps_per_s / rep.closed_loop_steps_per_s);
    logging_ns.push_back(1e9 * (logged.wall_s - rep.closed_loop_wall_s) /
                         static_cast<double>(r.timed_cycles));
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
  r.closed_loop_logged_steps_per_s = median(r.per_rep_closed_loop_logged_steps_per_s);
  r.logged_over_closed_loop = median(logged_ratio);
  r.log_closed_loop_ns_per_cycle = median(logging_ns);

  const LogCost log = measure_log_cost(s, settings.seconds, settings.repetitions);
  r.log_csv_ns_per_cycle = log.csv_ns_per_cycle;
  r.log_mcap_ns_per_cycle = log.mcap_ns_per_cycle;
  r.log_csv_bytes_per_cycle = log.csv_bytes_per_cycle;
  r.log_mcap_bytes_per_cycle = log.mcap_bytes_per_cycle;
  return r;
}

}  // namespace stride::bench
