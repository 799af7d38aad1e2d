#include "policy/observation.hpp"

#include <algorithm>

#include "control/walker_telemetry.hpp"
#include "control/walking_controller.hpp"

namespace stride::policy {

void fill_observation(const Observation& o, double velocity_desired_mps,
                      const control::WalkingController* walker, std::span<double> out) noexcept {
  for (int j = 0; j < kNumJoints; ++j) {
    out[j] = o.joint_position_rad[j];
    out[kNumJoints + j] = o.joint_velocity_radps[j];
  }
  out[8] = o.pelvis_pitch_rad;
  out[9] = o.pelvis_pitch_rate_radps;
  out[10] = o.pelvis_accel_mps2[0];
  out[11] = o.pelvis_accel_mps2[1];
  out[12] = o.pelvis_accel_mps2[2];
  out[13] = o.boom_forward_speed_mps;
  out[14] = o.contact_right ? 1.0 : 0.0;
  out[15] = o.contact_left ? 1.0 : 0.0;
  out[16] = velocity_desired_mps;
  if (out.size() >= static_cast<std::size_t>(kResidualObservationSize) && walker != nullptr) {
    const ControllerState& s = walker->state();
    const std::span<const double> tel = walker->telemetry();
    out[17] = s.stance == Side::kRight ? 1.0 : 0.0;
    out[18] = std::max(0.0, s.phase_time_s / walker->params().hlip.t_ssp_s);
    out[19] = tel[control::kTelHlipP];
    out[20] = tel[control::kTelHlipV];
  }
}

}  // namespace stride::policy
