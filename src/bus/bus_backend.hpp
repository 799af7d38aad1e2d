// The controller's side of a remote robot: read() waits for the robot's next Observation on
// /stride/observation, write() answers it on /stride/joint_command. The robot side (the sim node,
// later the hardware node) waits for that command before it advances, so a split run is lockstep.
#pragma once

#include <atomic>
#include <stdexcept>

#include "bus/topics.hpp"
#include "core/interfaces.hpp"

namespace stride::bus {

/// The peer did not answer within the configured timeout (discovery, observation, command).
class BusTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// The wait was cancelled (Ctrl-C / SIGTERM).
class BusCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BusBackend final : public Backend {
 public:
  /// `safe_kd_Nms_per_rad`: kd of the damping command stop() sends. `cancel` (may be null) ends
  /// every wait early with BusCancelled.
  BusBackend(Participant& participant, double safe_kd_Nms_per_rad,
             const std::atomic<bool>* cancel = nullptr);

  /// Waits until the robot's observation writer and command reader have matched, plus
  /// `extra_writers` (e.g. the walking-state log). Throws BusTimeout / BusCancelled.
  void connect(std::span<Writer* const> extra_writers = {});

  /// The next observation in order; throws BusTimeout after observation_timeout_s without one.
  Observation read() override;
  /// Publishes the command, stamped with the time of the observation it answers.
  void write(const JointCommand& command) override;
  /// Publishes a damping command; never throws.
  void stop() noexcept override;

  long observations() const { return observations_; }

 private:
  Participant& participant_;
  double safe_kd_;
  const std::atomic<bool>* cancel_;
  TopicReader obs_reader_;
  TopicWriter cmd_writer_;
  double last_time_s_ = 0.0;
  long observations_ = 0;
};

}  // namespace stride::bus
