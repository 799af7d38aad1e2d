// The one loop alone, with a fake back-end and controller: the order of a cycle, the stop paths
// (duration, fall, a polled stop request, an exception: the back-end always ends in stop()),
// telemetry in the record; the real-time pacer on an injected clock; the log ring (waits in
// lockstep, drops and counts on hardware); the metrics' discovery of a controller's outputs.
#include "runtime/loop.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "runtime/async_sink.hpp"
#include "runtime/metrics.hpp"
#include "runtime/pacer.hpp"

namespace stride::runtime {
namespace {

using ::testing::ElementsAre;

// A back-end whose clock advances one period per write(); it logs what happened to it.
class FakeBackend final : public Backend {
 public:
  explicit FakeBackend(std::vector<std::string>* events) : events_(events) {}
  Observation read() override {
    events_->push_back("read");
    Observation o;
    o.time_s = 1e-3 * static_cast<double>(writes_);
    return o;
  }
  void write(const JointCommand&) override {
    events_->push_back("write");
    ++writes_;
    if (throw_at_ >= 0 && writes_ == throw_at_) throw std::runtime_error("device gone");
  }
  void stop() noexcept override {
    events_->push_back("stop");
    ++stops;
  }
  std::span<const std::string_view> telemetry_names() const override { return names_; }
  std::span<const double> telemetry() const override { return values_; }

  long throw_at_ = -1;
  int stops = 0;

 private:
  std::vector<std::string>* events_;
  long writes_ = 0;
  std::array<std::string_view, 1> names_ = {"terrain_right"};
  std::array<double, 1> values_ = {3.0};
};

class FakeController final : public Controller {
 public:
  explicit FakeController(std::vector<std::string>* events) : events_(events) {}
  void reset(const Observation&) override { events_->push_back("reset"); }
  JointCommand update(const Observation& obs) override {
    events_->push_back("update");
    ++updates;
    values_[0] = obs.time_s;
    if (fall_at_s >= 0.0 && obs.time_s >= fall_at_s) state_.walk_state = WalkState::kFallen;
    return {};
  }
  void request_stop() override { ++stop_requests; }
  const ControllerState& state() const override { return state_; }
  std::span<const std::string_view> telemetry_names() const override { return names_; }
  std::span<const double> telemetry() const override { return values_; }

  double fall_at_s = -1.0;
  int updates = 0, stop_requests = 0;

 private:
  std::vector<std::string>* events_;
  ControllerState state_;
  std::array<std::string_view, 2> names_ = {"y_des_pitch", "y_act_pitch"};
  std::array<double, 2> values_ = {0.0, 0.5};
};

class RecordingSink final : public CycleSink {
 public:
  explicit RecordingSink(std::vector<std::string>* events) : events_(events) {}
  void begin(const TelemetryNames& names) override {
    events_->push_back("begin");
    controller_names.assign(names.controller.begin(), names.controller.end());
    backend_names.assign(names.backend.begin(), names.backend.end());
  }
  void write(const CycleRecord& r) override {
    events_->push_back("sink");
    records.push_back(r);
  }
  void end() override { events_->push_back("end"); }
  std::vector<std::string> controller_names, backend_names;
  std::vector<CycleRecord> records;

 private:
  std::vector<std::string>* events_;
};

class FlagStop final : public StopSource {
 public:
  bool stop_requested() const noexcept override { return flag; }
  StopKind stop_kind() const noexcept override { return kind; }
  std::string_view stop_reason() const noexcept override { return reason; }
  bool flag = false;
  StopKind kind = StopKind::kOperator;
  std::string reason;
};

TEST(Loop, ACycleIsReadUpdateRecordWriteAndTheRunEndsInStop) {
  std::vector<std::string> ev;
  FakeBackend backend(&ev);
  FakeController controller(&ev);
  RecordingSink sink(&ev);
  CycleSink* sinks[] = {&sink};
  LoopOptions o;
  o.duration_s = 0.002;
  const LoopResult r = run_lockstep(backend, controller, o, sinks);
  EXPECT_THAT(ev, ElementsAre("read", "reset", "begin", "update", "sink", "write", "read", "update",
                              "sink", "write", "read", "stop", "end"));
  EXPECT_EQ(r.cycles, 2);
  EXPECT_EQ(r.end, LoopEnd::kDuration);
  EXPECT_DOUBLE_EQ(r.time_s, 0.002);
  EXPECT_DOUBLE_EQ(r.last.time_s, 0.002);
  EXPECT_FALSE(r.fell);
}

TEST(Loop, TheRecordCarriesBothComponentsTelemetryUnderTheirNames) {
  std::vector<std::string> ev;
  FakeBackend backend(&ev);
  FakeController controller(&ev);
  RecordingSink sink(&ev);
  CycleSink* sinks[] = {&sink};
  LoopOptions o;
  o.duration_s = 0.003;
  run_lockstep(backend, controller, o, sinks);
  EXPECT_THAT(sink.controller_names, ElementsAre("y_des_pitch", "y_act_pitch"));
  EXPECT_THAT(sink.backend_names, ElementsAre("terrain_right"));
  ASSERT_EQ(sink.records.size(), 3u);
  EXPECT_EQ(sink.records[2].controller_count, 2);
  EXPECT_DOUBLE_EQ(sink.records[2].controller_values()[0], 0.002);  // this cycle's value
  EXPECT_DOUBLE_EQ(sink.records[2].backend_values()[0], 3.0);
  EXPECT_FALSE(sink.records[2].has_diag);
  EXPECT_EQ(sink.records[2].diagnostics(), nullptr);
}

TEST(Loop, AStopRequestEndsTheRunBeforeTheNextUpdate) {
  std::vector<std::string> ev;
  FakeBackend backend(&ev);
  FakeController controller(&ev);
  FlagStop stop;
  // A sink that asks for the stop during the third cycle.
  class Trigger final : public CycleSink {
   public:
    explicit Trigger(FlagStop* s) : s_(s) {}
    void write(const CycleRecord&) override {
      if (++n_ == 3) s_->flag = true;
    }
    FlagStop* s_;
    int n_ = 0;
  } trigger(&stop);
  CycleSink* sinks[] = {&trigger};
  const StopSource* stops[] = {&stop};
  LoopOptions o;
  o.duration_s = 10.0;
  o.stop_sources = stops;
  stop.kind = StopKind::kFault;
  stop.reason = "link lost: the peer went silent";
  const LoopResult r = run_lockstep(backend, controller, o, sinks);
  EXPECT_EQ(r.end, LoopEnd::kStopRequested);
  EXPECT_EQ(r.cycles, 3);
  EXPECT_EQ(controller.updates, 3);
  EXPECT_EQ(backend.stops, 1);
  // What the source said of itself outlives it: the outcome is decided after the loop.
  EXPECT_EQ(r.stop_kind, StopKind::kFault);
  stop.reason = "changed";
  EXPECT_EQ(r.stop_reason, "link lost: the peer went silent");
}

TEST(Loop, AStopSourceIsTheOperatorsRequestUnlessItSaysOtherwise) {
  class Plain final : public StopSource {
   public:
    bool stop_requested() const noexcept override { return true; }
  } plain;
  std::vector<std::string> ev;
  FakeBackend backend(&ev);
  FakeController controller(&ev);
  const StopSource* stops[] = {&plain};
  LoopOptions o;
  o.stop_sources = stops;
  const LoopResult r = run_lockstep(backend, controller, o);
  EXPECT_EQ(r.end, LoopEnd::kStopRequested);
  EXPECT_EQ(r.cycles, 0);
  EXPECT_EQ(r.stop_kind, StopKind::kOperator);
  EXPECT_EQ(r.stop_reason, "");
}

TEST(Loop, AFallEndsTheRunAfterTheGraceTime) {
  std::vector<std::string> ev;
  FakeBackend backend(&ev);
  FakeController controller(&ev);
  controller.fall_at_s = 0.010;
  LoopOptions o;
  o.duration_s = 10.0;
  o.after_fall_s = 0.0045;
  const LoopResult r = run_lockstep(backend, controller, o);
  EXPECT_TRUE(r.fell);
  EXPECT_EQ(r.end, LoopEnd::kFell);
  EXPECT_EQ(r.cycles, 16);  // cycles at t = 0 .. 0.015 s (fell at 0.010)
  EXPECT_EQ(backend.stops, 1);
}

TEST(Loop, StopAtAsksTheControllerOnce) {
  std::vector<std::string> ev;
  FakeBackend backend(&ev);
  FakeController controller(&ev);
  LoopOptions o;
  o.duration_s = 0.010;
  o.stop_at_s = 0.004;
  run_lockstep(backend, controller, o);
  EXPECT_EQ(controller.stop_requests, 1);
}

TEST(Loop, AnExceptionStopsTheBackendBeforeItPropagates) {
  std::vector<std::string> ev;
  FakeBackend backend(&ev);
  backend.throw_at_ = 2;
  FakeController controller(&ev);
  LoopOptions o;
  o.duration_s = 10.0;
  EXPECT_THROW(run_lockstep(backend, controller, o), std::runtime_error);
  EXPECT_EQ(backend.stops, 1);
  EXPECT_EQ(ev.back(), "stop");
}

TEST(Loop, TooMuchTelemetryIsRefusedBeforeTheFirstCycle) {
  std::vector<std::string> ev;
  FakeBackend backend(&ev);
  class Chatty final : public Controller {
   public:
    void reset(const Observation&) override {}
    JointCommand update(const Observation&) override { return {}; }
    void request_stop() override {}
    const ControllerState& state() const override { return st_; }
    std::span<const std::string_view> telemetry_names() const override { return names_; }
    ControllerState st_;
    std::array<std::string_view, kMaxTelemetry + 1> names_{};
  } chatty;
  LoopOptions o;
  try {
    run_lockstep(backend, chatty, o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("49 telemetry values; at most 48"));
  }
  EXPECT_EQ(backend.stops, 1);
}

// A pacer that records what it was asked.
class RecordingPacer final : public Pacer {
 public:
  void start() noexcept override { ++starts; }
  void wait(double due_s) noexcept override { dues.push_back(due_s); }
  int starts = 0;
  std::vector<double> dues;
};

TEST(Loop, ThePacerHoldsEachCycleUntilItIsDue) {
  std::vector<std::string> ev;
  FakeBackend backend(&ev);
  FakeController controller(&ev);
  RecordingPacer pacer;
  LoopOptions o;
  o.duration_s = 0.003;
  o.control_period_s = 1e-3;
  o.pacer = &pacer;
  run_lockstep(backend, controller, o);
  EXPECT_EQ(pacer.starts, 1);
  EXPECT_THAT(pacer.dues, ElementsAre(0.001, 0.002, 0.003));
}

// A clock the test moves: sleeping jumps to the deadline, work takes what the test says.
class FakeClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override { return now; }
  void sleep_until_ns(std::int64_t t_ns) noexcept override {
    ++sleeps;
    if (t_ns > now) now = t_ns;
  }
  std::int64_t now = 1'000'000'000;
  int sleeps = 0;
};

TEST(RealTimePacer, SleepsToDeadlinesAndRebasesOnceAfterAnOverrun) {
  FakeClock clock;
  RealTimePacer pacer({1.0, 0.0}, &clock);
  pacer.start();
  const std::int64_t t0 = clock.now;
  for (int k = 1; k <= 10; ++k) {
    clock.now += 200'000;  // each cycle works 0.2 ms of its 1 ms
    pacer.wait(1e-3 * k);
    EXPECT_EQ(clock.now, t0 + k * 1'000'000) << "never early, never late";
  }
  EXPECT_EQ(pacer.overruns(), 0);
  clock.now += 15'000'000;  // a stalled cycle: 15 ms
  pacer.wait(0.011);
  EXPECT_EQ(pacer.overruns(), 1);
  const std::int64_t after = clock.now;
  pacer.wait(0.012);
  EXPECT_EQ(clock.now, after + 1'000'000) << "the schedule restarts from the late cycle";
  EXPECT_EQ(pacer.overruns(), 1) << "one overrun, no burst of late cycles";
  EXPECT_EQ(pacer.cycles(), 12);
  EXPECT_DOUBLE_EQ(pacer.max_wake_latency_s(), 0.0);
}

TEST(RealTimePacer, ToleratesLagUpToItsLimitAndRunsSlowMotion) {
  FakeClock clock;
  RealTimePacer pacer({0.5, 0.020}, &clock);  // half speed, 20 ms of lag tolerated
  pacer.start();
  const std::int64_t t0 = clock.now;
  pacer.wait(0.001);
  EXPECT_EQ(clock.now, t0 + 2'000'000) << "1 ms of run time is 2 ms of wall time at rate 0.5";
  clock.now += 12'000'000;  // 10 ms late: within the tolerance, catch up
  pacer.wait(0.002);
  EXPECT_EQ(pacer.overruns(), 0);
  EXPECT_EQ(clock.now, t0 + 14'000'000);
  clock.now += 30'000'000;
  pacer.wait(0.003);
  EXPECT_EQ(pacer.overruns(), 1);
}

// A sink that blocks until released: stands for a log writer that fell behind.
class GateSink final : public CycleSink {
 public:
  void write(const CycleRecord& r) override {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [&] { return open_; });
    times.push_back(r.obs.time_s);
  }
  void open() {
    {
      std::lock_guard<std::mutex> lock(m_);
      open_ = true;
    }
    cv_.notify_all();
  }
  std::vector<double> times;  // read only after end()

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool open_ = false;
};

TEST(AsyncSink, InLockstepAFullRingWaitsAndLosesNothing) {
  GateSink gate;
  AsyncSink ring({&gate}, {4, false});
  ring.begin({});
  std::atomic<int> written{0};
  std::thread producer([&] {
    CycleRecord r;
    for (int i = 0; i < 20; ++i) {
      r.obs.time_s = i;
      ring.write(r);
      ++written;
    }
  });
  // The writer holds one record, the ring four: the producer cannot be further than that.
  for (int spin = 0; spin < 200 && written.load() < 5; ++spin) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_LE(written.load(), 6) << "the producer ran past a full ring";
  gate.open();
  producer.join();
  ring.end();
  ASSERT_EQ(gate.times.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(gate.times[i], i);
  EXPECT_EQ(ring.dropped(), 0);
}

TEST(AsyncSink, OnHardwareAFullRingDropsAndCountsButNeverWaits) {
  GateSink gate;
  AsyncSink ring({&gate}, {4, true});
  ring.begin({});
  CycleRecord r;
  for (int i = 0; i < 20; ++i) {
    r.obs.time_s = i;
    ring.write(r);  // returns at once even though nothing is being written
  }
  gate.open();
  ring.end();
  EXPECT_GT(ring.dropped(), 0);
  EXPECT_EQ(static_cast<long>(gate.times.size()) + ring.dropped(), 20);
  EXPECT_EQ(gate.times.front(), 0.0) << "the oldest records are kept, the newest dropped";
}

TEST(AsyncSink, ADownstreamErrorComesBackFromEnd) {
  class Failing final : public CycleSink {
   public:
    void write(const CycleRecord&) override { throw std::runtime_error("disk full"); }
  } failing;
  AsyncSink ring({&failing}, {8, false});
  ring.begin({});
  CycleRecord r;
  for (int i = 0; i < 20; ++i) ring.write(r);  // never blocks on the dead writer
  EXPECT_THROW(ring.end(), std::runtime_error);
}

TEST(Metrics, FindTheOutputPairsAndTheIkOfAnyController) {
  MetricsAccumulator m({3.0, 12.0, 1e-3, 9.81, {}});
  const std::array<std::string_view, 5> names = {"y_des_pitch", "other", "y_act_pitch", "ik_error",
                                                 "ik_ok"};
  m.begin({names, {}});
  CycleRecord r;
  r.state.walk_state = WalkState::kWalking;
  r.controller_count = 5;
  r.controller_telemetry[0] = 0.1;  // desired
  r.controller_telemetry[2] = 0.4;  // actual: error 0.3
  r.controller_telemetry[3] = 1e-6;
  r.controller_telemetry[4] = 0.0;  // not converged
  for (int i = 0; i < 10; ++i) m.write(r);
  const Summary s = m.finish(0.01, 1.0);
  ASSERT_EQ(s.output_rms.size(), 1u);
  EXPECT_EQ(s.output_rms[0].first, "pitch");
  EXPECT_NEAR(s.output_rms[0].second, 0.3, 1e-12);
  EXPECT_NEAR(s.ik_error_rms, 1e-6, 1e-15);
  EXPECT_EQ(s.ik_failures, 10);
}

TEST(Metrics, WhatAControllerDoesNotReportIsNotMeasured) {
  MetricsAccumulator m({3.0, 12.0, 1e-3, 9.81, {}});
  m.begin({});
  CycleRecord r;
  r.state.walk_state = WalkState::kWalking;
  m.write(r);
  const Summary s = m.finish(0.001, 1.0);
  EXPECT_TRUE(s.output_rms.empty());
  EXPECT_TRUE(std::isnan(s.ik_error_rms));
  EXPECT_EQ(s.ik_failures, -1);
  EXPECT_FALSE(s.has_push);
}

}  // namespace
}  // namespace stride::runtime
