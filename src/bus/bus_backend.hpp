// The two ends of a split run on DDS. BusBackend is the controller node's robot: read() waits for
// the robot's next Observation on /stride/observation, write() answers it on
// /stride/joint_command. RemoteController is the robot node's controller: update() publishes the
// observation and waits for the command, walking state and telemetry stamped with its time. Each
// end runs the one loop (runtime::run_lockstep); a peer gone silent or Ctrl-C is a stop request
// the loop polls, so the motors go to damping without an exception crossing the loop.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "bus/topics.hpp"
#include "core/interfaces.hpp"

namespace stride::bus {

/// Why a bus end stopped waiting.
enum class BusWait : std::uint8_t { kOk, kTimeout, kCancelled };

class BusBackend final : public Backend, public StopSource {
 public:
  /// `safe`: what stop() sends (the controller's safe_command()). `cancel` (may be null) ends
  /// every wait early.
  BusBackend(Participant& participant, const JointCommand& safe,
             const std::atomic<bool>* cancel = nullptr);

  /// Waits until the robot's observation writer and command reader have matched, plus
  /// `extra_writers` (the walking state and telemetry). kTimeout / kCancelled: why in message().
  BusWait connect(std::span<Writer* const> extra_writers = {});

  /// The next observation in order. Without one within the timeout (or when cancelled) it
  /// returns the last one with link_ok = false and stop_requested() turns true.
  Observation read() override;
  /// Publishes the command, stamped with the time of the observation it answers.
  void write(const JointCommand& command) override;
  /// Publishes the safe command; never throws.
  void stop() noexcept override;
  bool stop_requested() const noexcept override { return status_ != BusWait::kOk; }
  /// A robot gone silent is a fault; a cancelled wait (Ctrl-C) the operator's request.
  StopKind stop_kind() const noexcept override {
    return status_ == BusWait::kCancelled ? StopKind::kOperator : StopKind::kFault;
  }
  std::string_view stop_reason() const noexcept override { return message_; }

  BusWait status() const { return status_; }
  /// What went wrong, for the operator ("" while fine).
  const std::string& message() const { return message_; }
  long observations() const { return observations_; }

 private:
  Participant& participant_;
  JointCommand safe_;
  const std::atomic<bool>* cancel_;
  TopicReader obs_reader_;
  TopicWriter cmd_writer_;
  Observation last_{};
  double last_time_s_ = 0.0;
  long observations_ = 0;
  BusWait status_ = BusWait::kOk;
  std::string message_;
};

class RemoteController final : public Controller, public StopSource {
 public:
  /// `telemetry_names`: those of the controller the controller node runs (the robot node builds
  /// the same controller from the same scenario to learn them; it never runs it). The storage
  /// must outlive this object. First answers may take `first_timeout_s` (discovery), later ones
  /// `timeout_s`; without an answer update() returns `safe` (the robot's damping) and the loop
  /// stops at the next cycle.
  RemoteController(Participant& participant, std::span<const std::string_view> telemetry_names,
                   double first_timeout_s, double timeout_s, const JointCommand& safe,
                   const std::atomic<bool>* cancel = nullptr);

  /// Waits until the controller node's readers and writers have matched.
  BusWait connect(double timeout_s);

  void reset(const Observation& /*first*/) override {}
  JointCommand update(const Observation& obs) override;
  /// The controller node runs the scenario's stop time itself.
  void request_stop() override {}
  const ControllerState& state() const override { return state_; }
  std::span<const std::string_view> telemetry_names() const override { return names_; }
  std::span<const double> telemetry() const override { return {values_.data(), names_.size()}; }
  bool stop_requested() const noexcept override { return status_ != BusWait::kOk; }
  /// A controller gone silent is a fault; a cancelled wait (Ctrl-C) the operator's request.
  StopKind stop_kind() const noexcept override {
    return status_ == BusWait::kCancelled ? StopKind::kOperator : StopKind::kFault;
  }
  std::string_view stop_reason() const noexcept override { return message_; }

  /// The run is over: publishes the last observation (the controller node's loop ends on it)
  /// and waits up to `timeout_s` for it to be acknowledged.
  void finish(const Observation& last, double timeout_s);

  BusWait status() const { return status_; }
  const std::string& message() const { return message_; }
  long answers() const { return answers_; }

 private:
  BusWait wait_stamped(TopicReader& reader, double stamp_s, double timeout_s, int kind);

  std::span<const std::string_view> names_;
  double first_timeout_s_, timeout_s_;
  JointCommand safe_;
  const std::atomic<bool>* cancel_;
  TopicWriter obs_writer_;
  TopicReader cmd_reader_, state_reader_, telemetry_reader_;
  ControllerState state_;
  JointCommand cmd_;
  std::array<double, kMaxTelemetry> values_{};
  CycleRecord scratch_;  // the observation to publish, as a record
  long answers_ = 0;
  BusWait status_ = BusWait::kOk;
  std::string message_;
};

}  // namespace stride::bus
