// The policy observation: one layout shared by the learning environment (learn/walk_env) and the
// deployed policy controller (policy_controller), so a policy trained in one sees the same
// vector in the other. What the hardware measures (Observation, in its order), the desired
// speed, and at the step-residual level the H-LIP's own state from those measurements.
#pragma once

#include <array>
#include <limits>
#include <span>
#include <string_view>

#include "core/types.hpp"

namespace stride::control {
class WalkingController;
}

namespace stride::policy {

inline constexpr int kBaseObservationSize = 17;      ///< the joint-target level
inline constexpr int kResidualObservationSize = 21;  ///< the step-residual level

inline constexpr std::array<std::string_view, kResidualObservationSize> kObservationNames = {
    "right_hip_rad",
    "right_knee_rad",
    "left_hip_rad",
    "left_knee_rad",
    "right_hip_radps",
    "right_knee_radps",
    "left_hip_radps",
    "left_knee_radps",
    "pelvis_pitch_rad",
    "pelvis_pitch_rate_radps",
    "pelvis_accel_x_mps2",
    "pelvis_accel_y_mps2",
    "pelvis_accel_z_mps2",
    "boom_forward_speed_mps",
    "contact_right",
    "contact_left",
    "velocity_desired_mps",
    "hlip_stance_right",
    "hlip_step_phase",
    "hlip_p_m",
    "hlip_v_mps"};

namespace detail {
inline constexpr double kInf = std::numeric_limits<double>::infinity();
}
/// Bounds of each entry (the switches, the stance and the phase; the rest unbounded).
inline constexpr std::array<double, kResidualObservationSize> kObservationLow = {
    -detail::kInf, -detail::kInf, -detail::kInf, -detail::kInf, -detail::kInf, -detail::kInf,
    -detail::kInf, -detail::kInf, -detail::kInf, -detail::kInf, -detail::kInf, -detail::kInf,
    -detail::kInf, -detail::kInf, 0.0,           0.0,           -detail::kInf, 0.0,
    0.0,           -detail::kInf, -detail::kInf};
inline constexpr std::array<double, kResidualObservationSize> kObservationHigh = {
    detail::kInf, detail::kInf, detail::kInf, detail::kInf, detail::kInf, detail::kInf,
    detail::kInf, detail::kInf, detail::kInf, detail::kInf, detail::kInf, detail::kInf,
    detail::kInf, detail::kInf, 1.0,          1.0,          detail::kInf, 1.0,
    detail::kInf, detail::kInf, detail::kInf};

/// Writes the first out.size() entries (kBaseObservationSize or kResidualObservationSize); the
/// residual entries need `walker` (the H-LIP whose state they are). No allocation.
void fill_observation(const Observation& obs, double velocity_desired_mps,
                      const control::WalkingController* walker, std::span<double> out) noexcept;

}  // namespace stride::policy
