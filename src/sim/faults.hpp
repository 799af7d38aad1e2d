// Fault injection for the simulation (`sim.faults`, docs/simulation.md "Fault injection"): what
// breaks, when, and the pure functions that break it. The back-end applies these where its models
// produce what the host and the motor controller receive -- encoder counts at the servo's samples,
// IMU reads, the foot switches' lines, command frames on the link -- and runs the host's own checks
// (sensing/host_checks.hpp) and the firmware's watchdog (control/servo/safety.h) on the result, so
// a fault is detected, or missed, as it would be on the robot. Random parts (which edges a counter
// misses, which frames are lost, when a switch chatters) come from one seeded stream per fault:
// the same seed gives the same run. Nothing allocates after construction.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <string_view>
#include <vector>

#include "config/config.hpp"
#include "core/types.hpp"

namespace stride::sim {

enum class FaultType : std::uint8_t {
  kEncoderGlitch,      ///< the joint's counter jumps by `counts` at start_s (and keeps the error)
  kEncoderLostCounts,  ///< the counter misses each edge with probability `fraction` for a while
  kImuDropout,         ///< every read of the IMU fails for duration_s
  kImuNan,             ///< the IMU's reads are NaN for duration_s
  kImuBias,            ///< a bias step on the gyro and/or accelerometer from start_s
  kContactStuck,       ///< the foot switch's line holds `state` for duration_s
  kContactBounce,      ///< the line chatters: pulses at the wrong level for duration_s
  kLinkLoss,           ///< each command frame is lost with probability `fraction` for duration_s
  kLinkDelay,          ///< command frames arrive `delay_s` late for duration_s
  kControllerStall,    ///< the host sends no command frame for duration_s
  kControllerDead,     ///< the host sends no command frame from start_s on
};
inline constexpr std::array<std::string_view, 11> kFaultTypeNames = {
    "encoder_glitch", "encoder_lost_counts", "imu_dropout",    "imu_nan",
    "imu_bias",       "contact_stuck",       "contact_bounce", "link_loss",
    "link_delay",     "controller_stall",    "controller_dead"};
inline std::string_view name(FaultType t) { return kFaultTypeNames[static_cast<int>(t)]; }

enum class ImuSite : std::uint8_t { kPelvis, kBoom };

/// The longest extra latency a link_delay fault may add (s): the back-end's command ring holds it.
inline constexpr double kMaxFaultDelay_s = 0.5;

/// One entry of `sim.faults`. Only the fields of its type mean anything.
struct FaultSpec {
  FaultType type = FaultType::kEncoderGlitch;
  double start_s = 0.0;
  /// How long it acts (s): 0 for a one-off (encoder_glitch), +inf for one that lasts to the end of
  /// the run (controller_dead, an imu_bias without duration_s).
  double duration_s = 0.0;
  int joint = 0;                   ///< encoder faults: kJointNames index
  ImuSite imu = ImuSite::kPelvis;  ///< IMU faults
  Side foot = Side::kRight;        ///< contact faults
  std::int32_t counts = 0;         ///< encoder_glitch: the jump (counts, signed)
  double fraction = 0.0;           ///< encoder_lost_counts, link_loss: probability in (0, 1]
  double gyro_bias_radps = 0.0;    ///< imu_bias: pelvis gyro y / boom gyro z
  std::array<double, 3> accel_bias_mps2{};  ///< imu_bias: pelvis accelerometer x y z
  bool closed = false;                      ///< contact_stuck: the level the line is stuck at
  double rate_hz = 0.0;                     ///< contact_bounce: mean pulses per second
  double pulse_s = 0.0;                     ///< contact_bounce: longest pulse
  int delay_cycles = 0;                     ///< link_delay: extra latency in control periods

  double end_s() const { return start_s + duration_s; }
};

/// Reads `sim.faults` (a list of maps; `[]` none). Every key of an entry is required unless the
/// docs say otherwise, and keys its type does not read are unknown keys; out-of-range values,
/// names and types fail with a ConfigError naming file, key and the allowed values.
std::vector<FaultSpec> parse_faults(const config::Section& sim, double control_period_s);

/// The index of the fault that starts first (the earliest start_s, the first listed of equals);
/// -1 for none.
int first_fault(const std::vector<FaultSpec>& faults);

/// Whether a fault acts at time t_s (s): start_s <= t < end_s, with the rounding of a sum of
/// physics steps absorbed.
bool acting(const FaultSpec& f, double t_s);

/// The faults of one run and their state. The back-end calls each hook where its model produces
/// the data the hook changes; every hook records the first time its fault changed anything (the
/// fault's detectable time).
class FaultInjector {
 public:
  /// stream_seed: the run's SeedStream::kFaults stream; fault i draws from its own sub-stream of
  /// it.
  FaultInjector(std::vector<FaultSpec> faults, std::uint64_t stream_seed);

  const std::vector<FaultSpec>& faults() const { return faults_; }
  bool empty() const { return faults_.empty(); }
  bool has_encoder_faults() const { return has_encoder_faults_; }
  /// 1 while a fault acts at t_s, or for the control period after a one-off fault's start.
  bool any_acting(double t_s, double period_s) const;

  /// The counter error (counts) of `joint`'s encoder at a firmware sample at t_s whose true count
  /// is true_counts: what the counter reads minus what an intact one would. Call at every sample.
  std::int32_t encoder_error(int joint, double t_s, std::int32_t true_counts);
  /// One read of an IMU at t_s: false when the read fails (dropout); else the gyro (pelvis y /
  /// boom z, rad/s) and, for the pelvis, the accelerometer (m/s^2) as the faults leave them.
  bool imu_read(ImuSite imu, double t_s, double& gyro_radps, std::array<double, 3>* accel_mps2);
  /// The level the host reads on a foot switch's line at t_s, given the intact line's level.
  bool contact_line(Side foot, double t_s, bool line);

  /// What happens to a command frame the host would send at t_s and the servo would receive at
  /// due_s (the link's latency without faults).
  struct Frame {
    bool sent = true;   ///< false: the host sent nothing (a stalled or dead controller)
    bool lost = false;  ///< sent, never received
    int extra_delay_cycles = 0;
  };
  Frame command_frame(double t_s, double due_s);

  /// Fault i's detectable time (NaN: not yet).
  double detectable_s(int i) const { return state_[static_cast<std::size_t>(i)].detectable_s; }

 private:
  struct State {
    std::mt19937_64 rng;
    double detectable_s = std::numeric_limits<double>::quiet_NaN();
    bool applied = false;  // encoder_glitch: the jump is in the counter
    // contact_bounce: the current (or next) pulse
    double pulse_start_s = std::numeric_limits<double>::quiet_NaN();
    double pulse_end_s = std::numeric_limits<double>::quiet_NaN();
  };
  double uniform(State& s);  // [0, 1)
  static void mark(State& s, double t_s);

  std::vector<FaultSpec> faults_;
  std::vector<State> state_;
  bool has_encoder_faults_ = false;
  std::array<std::int32_t, kNumJoints> encoder_error_{};
  std::array<std::int32_t, kNumJoints> last_true_counts_{};
  std::array<bool, kNumJoints> have_last_counts_{};
};

}  // namespace stride::sim
