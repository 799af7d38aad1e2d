// The telemetry of stride's walking controllers (the H-LIP walker and the examples built from the
// same pieces): the paper's outputs desired and actual (eq. 4, plus the IK's COM x), the reduced
// model's state, the planned step and the IK's result. Metrics find the IK by ik_error / ik_ok.
//
// The naming convention says which outputs are tracked: a pair y_des_<name> / y_act_<name> is an
// output the controller tracks -- the metrics report its RMS error while walking (summary.json
// output_rms) and the report plots it (Fig. 5). COM x is not tracked: while walking the walkers
// hand the IK the measured COM x as its target (the pendulum moves it; the stance leg holds
// height and pitch), so its "error" would be zero by construction. Its two values are logged
// under names that form no pair: com_x_target_m (what the IK was given) and com_x_m (measured).
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "control/ik.hpp"

namespace stride::control {

enum WalkerTelemetryIndex : int {
  kTelYDes = 0,                        ///< desired outputs, kNumOutputs values (names above)
  kTelYAct = kTelYDes + kNumOutputs,   ///< actual outputs, kNumOutputs values
  kTelHlipP = kTelYAct + kNumOutputs,  ///< COM x relative to the stance foot (m)
  kTelHlipV,                           ///< its velocity (m/s)
  kTelHlipPPred,                       ///< predicted pre-impact p of the step in progress (m)
  kTelHlipVPred,                       ///< (m/s)
  kTelStepLength,                      ///< step length commanded for the step in progress (m)
  kTelIkError,                         ///< residual of the last IK solve (m / rad)
  kTelIkIterations,
  kTelIkOk,  ///< 1 converged, 0 not
  /// Centroidal angular momentum over m z0 (m/s): the swing leg's share of the H-LIP velocity
  /// when that is the angular momentum about the contact point (estimator.velocity), else 0.
  kTelHlipCentroidal,
  /// The push observer's external acceleration of the H-LIP velocity (m/s^2; 0 when it is off).
  kTelHlipDisturbance,
  kNumWalkerTelemetry,
};

inline constexpr std::array<std::string_view, kNumWalkerTelemetry> kWalkerTelemetryNames = {
    "com_x_target_m",
    "y_des_com_z",
    "y_des_swing_x",
    "y_des_swing_z",
    "y_des_pitch",
    "com_x_m",
    "y_act_com_z",
    "y_act_swing_x",
    "y_act_swing_z",
    "y_act_pitch",
    "hlip_p_m",
    "hlip_v_mps",
    "hlip_p_pred_m",
    "hlip_v_pred_mps",
    "step_length_m",
    "ik_error",
    "ik_iterations",
    "ik_ok",
    "hlip_centroidal_mps",
    "hlip_disturbance_mps2"};

/// The values, refreshed by the controller each tick.
struct WalkerTelemetry {
  std::array<double, kNumWalkerTelemetry> values{};

  void set_outputs(const Output5& desired, const Output5& actual) {
    for (int i = 0; i < kNumOutputs; ++i) {
      values[kTelYDes + i] = desired[i];
      values[kTelYAct + i] = actual[i];
    }
  }
  void set_ik(const IkResult& ik) {
    values[kTelIkError] = ik.error;
    values[kTelIkIterations] = ik.iterations;
    values[kTelIkOk] = ik.ok ? 1.0 : 0.0;
  }
  double output_desired(int i) const { return values[kTelYDes + i]; }
  double output_actual(int i) const { return values[kTelYAct + i]; }
  std::span<const double> span() const { return values; }
};

}  // namespace stride::control
