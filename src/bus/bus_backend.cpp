#include "bus/bus_backend.hpp"

#include <cstdio>
#include <string>

namespace stride::bus {

BusBackend::BusBackend(Participant& participant, double safe_kd_Nms_per_rad,
                       const std::atomic<bool>* cancel)
    : participant_(participant),
      safe_kd_(safe_kd_Nms_per_rad),
      cancel_(cancel),
      obs_reader_(participant, msg::TopicId::kObservation),
      cmd_writer_(participant, msg::TopicId::kJointCommand) {}

void BusBackend::connect(std::span<Writer* const> extra_writers) {
  const double t = participant_.config().discovery_timeout_s;
  auto check = [&](bool ok, const std::string& what) {
    if (cancel_ != nullptr && cancel_->load())
      throw BusCancelled("stopped while waiting for " + what);
    if (!ok) {
      throw BusTimeout("no " + what + " matched within " + std::to_string(t) +
                       " s (bus.discovery_timeout_s; is the robot node running on domain " +
                       std::to_string(participant_.config().domain_id) + " with transport " +
                       std::string(name(participant_.config().transport)) + "?)");
    }
  };
  check(obs_reader_.reader().wait_for_match(t, 1, cancel_),
        "writer of " + obs_reader_.reader().topic());
  check(cmd_writer_.writer().wait_for_match(t, 1, cancel_),
        "reader of " + cmd_writer_.writer().topic());
  for (Writer* w : extra_writers)
    check(w->wait_for_match(t, 1, cancel_), "reader of " + w->topic());
}

Observation BusBackend::read() {
  // The first observation may wait for the robot's own discovery; later ones are one cycle apart.
  const double timeout = observations_ == 0 ? participant_.config().discovery_timeout_s
                                            : participant_.config().observation_timeout_s;
  Observation obs;
  for (;;) {
    if (!obs_reader_.reader().wait(timeout, cancel_)) {
      if (cancel_ != nullptr && cancel_->load()) throw BusCancelled("stopped");
      throw BusTimeout("no observation on " + obs_reader_.reader().topic() + " within " +
                       std::to_string(timeout) + " s (bus.observation_timeout_s) after t = " +
                       std::to_string(last_time_s_) + " s");
    }
    if (!obs_reader_.take()) continue;
    if (msg::decode_observation(obs_reader_.bytes(), obs)) break;
    std::fprintf(stderr, "bus: dropped a malformed %s message (%u bytes)\n",
                 obs_reader_.reader().topic().c_str(), obs_reader_.sample().size);
  }
  last_time_s_ = obs.time_s;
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
    JointCommand cmd;
    cmd.mode = JointMode::kDamping;
    cmd.kd_Nms_per_rad.fill(safe_kd_);
    CdrSample& s = cmd_writer_.sample();
    s.size = static_cast<std::uint32_t>(
        msg::encode_joint_command(cmd, last_time_s_, {s.bytes.data(), s.bytes.size()}));
    if (s.size > 0) cmd_writer_.publish_sample();
  } catch (...) {
    // stop() runs on error paths; the robot side times out into damping on its own.
  }
}

}  // namespace stride::bus
