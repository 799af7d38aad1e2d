#include "bus/bus_backend.hpp"

#include <chrono>
#include <cstdio>
#include <string>

namespace stride::bus {
namespace {

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g s", s);
  return b;
}

bool cancelled(const std::atomic<bool>* cancel) { return cancel != nullptr && cancel->load(); }

}  // namespace

BusBackend::BusBackend(Participant& participant, const JointCommand& safe,
                       const std::atomic<bool>* cancel)
    : participant_(participant),
      safe_(safe),
      cancel_(cancel),
      obs_reader_(participant, msg::TopicId::kObservation),
      cmd_writer_(participant, msg::TopicId::kJointCommand) {}

BusWait BusBackend::connect(std::span<Writer* const> extra_writers) {
  const double t = participant_.config().discovery_timeout_s;
  const auto check = [&](bool ok, const std::string& what) {
    if (cancelled(cancel_)) {
      status_ = BusWait::kCancelled;
      message_ = "stopped while waiting for " + what;
      return false;
    }
    if (!ok) {
      status_ = BusWait::kTimeout;
      message_ = "no " + what + " matched within " + seconds(t) +
                 " (bus.discovery_timeout_s; is the robot node running on domain " +
                 std::to_string(participant_.config().domain_id) + " with transport " +
                 std::string(name(participant_.config().transport)) + "?)";
      return false;
    }
    return true;
  };
  if (!check(obs_reader_.reader().wait_for_match(t, 1, cancel_),
             "writer of " + obs_reader_.reader().topic()) ||
      !check(cmd_writer_.writer().wait_for_match(t, 1, cancel_),
             "reader of " + cmd_writer_.writer().topic())) {
    return status_;
  }
  for (Writer* w : extra_writers) {
    if (!check(w->wait_for_match(t, 1, cancel_), "reader of " + w->topic())) return status_;
  }
  return status_;
}

Observation BusBackend::read() {
  if (status_ != BusWait::kOk) return last_;
  // The first observation may wait for the robot's own discovery; later ones are one cycle apart.
  const double timeout = observations_ == 0 ? participant_.config().discovery_timeout_s
                                            : participant_.config().observation_timeout_s;
  Observation obs;
  for (;;) {
    if (!obs_reader_.reader().wait(timeout, cancel_)) {
      status_ = cancelled(cancel_) ? BusWait::kCancelled : BusWait::kTimeout;
      message_ = status_ == BusWait::kCancelled
                     ? "Ctrl-C or SIGTERM while waiting for an observation"
                     : "link lost: no observation on " + obs_reader_.reader().topic() + " within " +
                           seconds(timeout) + " (bus.observation_timeout_s) after t = " +
                           std::to_string(last_time_s_) + " s";
      last_.link_ok = false;
      return last_;
    }
    if (!obs_reader_.take()) continue;
    if (msg::decode_observation(obs_reader_.bytes(), obs)) break;
    std::fprintf(stderr, "bus: dropped a malformed %s message (%u bytes)\n",
                 obs_reader_.reader().topic().c_str(), obs_reader_.sample().size);
  }
  last_time_s_ = obs.time_s;
  last_ = obs;
  ++observations_;
  return obs;
}

void BusBackend::write(const JointCommand& command) {
  CdrSample& s = cmd_writer_.sample();
  s.size = static_cast<std::uint32_t>(
      msg::encode_joint_command(command, last_time_s_, {s.bytes.data(), s.bytes.size()}));
  if (s.size == 0 || !cmd_writer_.publish_sample()) {
    throw BusError(cmd_writer_.writer().topic() + ": could not send the joint command");
  }
}

void BusBackend::stop() noexcept {
  try {
    const JointCommand& cmd = safe_;
    CdrSample& s = cmd_writer_.sample();
    s.size = static_cast<std::uint32_t>(
        msg::encode_joint_command(cmd, last_time_s_, {s.bytes.data(), s.bytes.size()}));
    if (s.size > 0) cmd_writer_.publish_sample();
  } catch (...) {
    // stop() runs on error paths; the robot side times out into damping on its own.
  }
}

RemoteController::RemoteController(Participant& participant,
                                   std::span<const std::string_view> telemetry_names,
                                   double first_timeout_s, double timeout_s,
                                   const JointCommand& safe, const std::atomic<bool>* cancel)
    : names_(telemetry_names),
      first_timeout_s_(first_timeout_s),
      timeout_s_(timeout_s),
      safe_(safe),
      cancel_(cancel),
      obs_writer_(participant, msg::TopicId::kObservation),
      cmd_reader_(participant, msg::TopicId::kJointCommand),
      state_reader_(participant, msg::TopicId::kWalkingState),
      telemetry_reader_(participant, msg::TopicId::kControllerTelemetry) {}

BusWait RemoteController::connect(double timeout_s) {
  const bool ok =
      obs_writer_.writer().wait_for_match(timeout_s, 1, cancel_) &&
      cmd_reader_.reader().wait_for_match(timeout_s, 1, cancel_) &&
      state_reader_.reader().wait_for_match(timeout_s, 1, cancel_) &&
      (names_.empty() || telemetry_reader_.reader().wait_for_match(timeout_s, 1, cancel_));
  if (!ok) {
    status_ = cancelled(cancel_) ? BusWait::kCancelled : BusWait::kTimeout;
    message_ = status_ == BusWait::kCancelled
                   ? "stopped while waiting for a controller"
                   : "no controller matched within " + seconds(timeout_s);
  }
  return status_;
}

BusWait RemoteController::wait_stamped(TopicReader& r, double stamp_s, double timeout_s, int kind) {
  const msg::Stamp stamp = msg::to_stamp(stamp_s);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    // Older messages (answers to a previous cycle, e.g. a late damping command) are dropped.
    while (r.take()) {
      msg::HeaderData h;
      bool ok = false;
      if (kind == 0) {
        ok = msg::decode_joint_command(r.bytes(), cmd_, &h);
      } else if (kind == 1) {
        ok = msg::decode_walking_state(r.bytes(), state_, &h);
      } else {
        ok = msg::decode_telemetry(r.bytes(), {values_.data(), names_.size()}, &h);
      }
      if (ok && h.stamp.sec == stamp.sec && h.stamp.nanosec == stamp.nanosec) return BusWait::kOk;
    }
    const double left =
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    if (cancelled(cancel_)) return BusWait::kCancelled;
    if (left <= 0.0) return BusWait::kTimeout;
    r.reader().wait(left, cancel_);
  }
}

JointCommand RemoteController::update(const Observation& obs) {
  if (status_ != BusWait::kOk) return safe_;
  scratch_.obs = obs;
  obs_writer_.publish(scratch_);
  const double timeout = answers_ == 0 ? first_timeout_s_ : timeout_s_;
  BusWait w = wait_stamped(cmd_reader_, obs.time_s, timeout, 0);
  if (w == BusWait::kOk) w = wait_stamped(state_reader_, obs.time_s, timeout, 1);
  if (w == BusWait::kOk && !names_.empty())
    w = wait_stamped(telemetry_reader_, obs.time_s, timeout, 2);
  if (w != BusWait::kOk) {
    status_ = w;
    if (w == BusWait::kCancelled) message_ = "Ctrl-C or SIGTERM while waiting for the controller";
    if (w == BusWait::kTimeout) {
      char b[320];
      std::snprintf(b, sizeof b,
                    "link lost: no %sjoint command, walking state%s for t = %.4f s within %.2f s "
                    "(%s): motors to damping, run ends",
                    answers_ == 0 ? "first " : "", names_.empty() ? "" : " and telemetry",
                    obs.time_s, timeout,
                    answers_ == 0 ? "bus.discovery_timeout_s" : "bus.command_timeout_s");
      message_ = b;
    }
    return safe_;
  }
  ++answers_;
  return cmd_;
}

void RemoteController::finish(const Observation& last, double timeout_s) {
  scratch_.obs = last;
  obs_writer_.publish(scratch_);
  obs_writer_.writer().wait_for_acknowledgments(timeout_s);
}

}  // namespace stride::bus
