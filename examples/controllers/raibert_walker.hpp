// An example walking controller for the tutorial docs/tutorials/write-a-controller.md: the
// library's H-LIP step planner replaced by a Raibert-style foot-placement law, everything else
// reused from src/control/ (Bezier swing trajectory, Newton-Raphson IK, gravity compensation).
//
// Foot placement (Raibert 1986, "Legged robots that balance", the speed loop): the swing foot
// lands, relative to where the COM will be at touchdown, at
//     v T / 2  +  k_v (v - v_des)
// where v is the COM's forward speed at touchdown, T the step period and k_v a gain in seconds.
// The COM state relative to the stance foot comes from the library's LIP Kalman filter
// (control/lip_estimator.*) and is predicted to touchdown with the pendulum's closed-form
// solution. A once-per-step integral of the speed error (measured with the boom IMU) removes the
// offset the law leaves on a robot with heavy legs and rolling feet.
#pragma once

#include "config/config.hpp"
#include "control/armature_feedforward.hpp"
#include "control/bezier.hpp"
#include "control/ik.hpp"
#include "control/lip_estimator.hpp"
#include "control/touchdown.hpp"
#include "control/walker_telemetry.hpp"
#include "core/interfaces.hpp"
#include "model/planar_model.hpp"
#include "model/robot_description.hpp"

namespace stride::examples {

/// Everything tunable (config/controller/raibert_walk.yaml).
struct RaibertParams {
  double rate_hz = 1000.0;
  double step_period_s = 0.3;  ///< swing duration T
  double com_height_m = 0.34;  ///< COM height above the stance foot
  double velocity_desired_mps = 0.2;
  double velocity_ramp_mps2 = 0.5;            ///< v_des ramps from 0 at the first step
  double speed_gain_s = 0.1;                  ///< k_v
  double estimator_accel_noise_mps2 = 5.0;    ///< LIP filter: process noise
  double estimator_position_noise_m = 0.002;  ///< LIP filter: kinematic COM x noise
  double speed_integral_gain = 0.3;           ///< fraction of a step's speed error added per step
  double speed_integral_limit_mps = 0.15;
  double step_length_max_m = 0.25;
  control::TouchdownParams touchdown;  ///< the walking controller's touchdown rules
  control::GaitParams gait;            ///< swing height and end, COM height (t_ssp = T)
  control::IkParams ik;
  JointArray kp{};
  JointArray kd{};
  double damping_kd_Nms_per_rad = 1.0;  ///< the safe state
  double settle_s = 0.3;                ///< standing after touchdown before the first step
  double foot_spacing_m = -0.1;  ///< standing: the other foot's x relative to the stance foot
  double pitch_limit_rad = 0.7;
};

/// Reads and validates `controller` (type: raibert); file, key and range in every error.
RaibertParams parse_raibert_params(const config::Section& controller);

class RaibertWalker final : public Controller {
 public:
  RaibertWalker(const model::RobotDescription& robot, const RaibertParams& params);

  void reset(const Observation& first) override;
  JointCommand update(const Observation& obs) override;
  void request_stop() override { stop_requested_ = true; }
  const ControllerState& state() const override { return state_; }
  std::span<const std::string_view> telemetry_names() const override {
    return control::kWalkerTelemetryNames;
  }
  std::span<const double> telemetry() const override { return telemetry_.span(); }
  void set_velocity_desired(double v_mps) override { params_.velocity_desired_mps = v_mps; }
  double velocity_desired_mps() const override { return params_.velocity_desired_mps; }
  /// Damping with the safe state's kd (what fall() commands).
  JointCommand safe_command() const override {
    JointCommand c;
    c.mode = JointMode::kDamping;
    c.kd_Nms_per_rad.fill(params_.damping_kd_Nms_per_rad);
    return c;
  }

 private:
  void begin_step(Side stance);
  JointCommand track(const control::Output5& y_des, const control::Output5& yd_des,
                     bool right_contact, bool left_contact);
  JointCommand fall();

  model::RobotDescription robot_;
  model::PlanarModel model_;
  RaibertParams params_;
  model::ModelData data_;  // workspaces: nothing allocates per tick
  model::ModelData work_;
  model::Vector7 q_ = model::Vector7::Zero(), qd_ = model::Vector7::Zero();
  model::Vector7 ik_seed_ = model::Vector7::Zero();
  bool have_seed_ = false;
  ControllerState state_;
  control::WalkerTelemetry telemetry_;
  bool stop_requested_ = false;
  double t_ = 0.0, t_state_start_ = 0.0, t_step_start_ = 0.0;
  control::LipStateEstimator estimator_;
  double lambda_per_s_ = 0.0;                 // LIP natural frequency sqrt(g / z0)
  control::ArmatureFeedforward armature_ff_;  // the rotors' inertia torque (same as the H-LIP's)
  double v_goal_ = 0.0;                       // ramped desired speed
  double v_correction_ = 0.0;                 // speed integral
  double step_speed_sum_ = 0.0;
  long step_speed_count_ = 0;
  double x_sw_plus_ = 0.0, z_sw_plus_ = 0.0, z_com_plus_ = 0.0;  // at the start of the step
  control::TouchdownDetector touchdown_;
  double swing_z_target_ = 0.0;  // the swing height asked for at the last walking tick
};

}  // namespace stride::examples
