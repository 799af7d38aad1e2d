// Not a GoogleTest: compiled as freestanding C++11 (and by avr-g++ when present) to keep the servo
// headers firmware-clean. It instantiates every function so templates and inlines are checked.
#include "control/servo/fixed_servo.h"
#include "control/servo/joint_servo.h"
#include "control/servo/motor_model.h"
#include "control/servo/pwm_duty.h"
#include "control/servo/velocity_estimator.h"

namespace {

// Aggregate initialisation as the firmware writes it (C++11: no default member initialisers).
const stride::servo::MotorParams kMotor = {1.3f, 0.014f, 0.0186f, 71.2f, 12.0f};
const stride::servo::JointLimits kLimits = {-1.7f, 1.7f, 9.0f, 0.95f, 0.2f};
const stride::servo::EncoderConfig kEncoder = {1993.6f};
const stride::servo::VelocityEstimatorParams kFilter = {50.0f, 8};

}  // namespace

float stride_servo_freestanding_check(int32_t counts, float dt_s) {
  stride::servo::VelocityEstimator est = {};
  const float q = stride::servo::counts_to_rad(counts, kEncoder);
  const float qd = stride::servo::velocity_estimator_update(est, kFilter, q, dt_s);
  const stride::servo::ServoCommand cmd = {
      stride::servo::kModeActive, 0.1f, 0.0f, 40.0f, 1.0f, 0.5f};
  const stride::servo::ServoOutput out =
      stride::servo::servo_update(cmd, q, qd, kLimits, kMotor, 12.0f);
  return out.duty + stride::servo::voltage_to_torque(kMotor, out.voltage_V, qd) +
         stride::servo::current_A(kMotor, out.voltage_V, qd) +
         stride::servo::back_emf_damping_Nms_per_rad(kMotor) +
         stride::servo::voltage_gain_Nm_per_V(kMotor) +
         (stride::servo::motor_params_valid(kMotor) ? 1.0f : 0.0f);
}

int32_t stride_fixed_servo_freestanding_check(int32_t counts, uint8_t ticks) {
  namespace servo = stride::servo;
  const servo::FixedJointLimits lim = servo::fixed_joint_limits_derive(kLimits, kEncoder);
  const servo::FixedMotorDrive drive = servo::fixed_motor_drive_derive(kMotor, 12.0f);
  const servo::FixedVelocityParams vp = servo::fixed_velocity_derive(kFilter, kEncoder, 1e-3f);
  servo::FixedVelocityEstimator est;
  servo::fixed_velocity_reset(est, 0);
  servo::fixed_velocity_update(est, vp, counts, ticks);
  const servo::FixedServoCommand cmd = {servo::kModeActive, 1000, 0, 4000, 1000, 500};
  const servo::FixedServoOutput out =
      servo::fixed_servo_update(cmd, servo::fixed_counts_to_angle_e4(counts, lim),
                                servo::fixed_velocity_mradps(est), lim, drive);
  const servo::BridgeCommand bridge = servo::bridge_from_duty_e4(out.duty_e4);
  return out.duty_e4 + out.tau_cmd_uNm + servo::angle_e4_from_rad(0.1f) +
         servo::velocity_mradps_from_radps(0.2f) + servo::duty_e4(bridge) +
         servo::pwm_compare_value(bridge.high_clocks);
}
