#include "control/bezier.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace stride::control {

Bezier<5> swing_z_bezier(double z_start_m, double z_max_m, double z_end_m) {
  const double p0 = z_start_m;
  const double p1 = z_start_m + (z_max_m - z_start_m) / 3.0;
  const double p4 = z_end_m + (z_max_m - z_end_m) / 3.0;
  const double p5 = z_end_m;
  // Degree-5 Bernstein weights at s = 0.5 are [1 5 10 10 5 1]/32 for the value and
  // 5/16 [-1 -3 -2 2 3 1] for the slope; two linear conditions in (p2, p3).
  const double sum = (32.0 * z_max_m - p0 - 5.0 * p1 - 5.0 * p4 - p5) / 10.0;  // p2 + p3
  const double diff = (p0 + 3.0 * p1 - 3.0 * p4 - p5) / 2.0;                   // p3 - p2
  return Bezier<5>{{p0, p1, 0.5 * (sum - diff), 0.5 * (sum + diff), p4, p5}};
}

void validate_gait_params(const GaitParams& params) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("GaitParams: ") + what);
  };
  require(std::isfinite(params.t_ssp_s) && params.t_ssp_s > 0.0, "t_ssp_s must be finite, > 0");
  require(std::isfinite(params.z0_m) && params.z0_m > 0.0, "z0_m must be finite, > 0");
  require(std::isfinite(params.swing_height_m) && params.swing_height_m > 0.0,
          "swing_height_m must be finite, > 0");
  require(std::isfinite(params.swing_z_end_m) && params.swing_z_end_m <= 0.0,
          "swing_z_end_m must be finite, <= 0");
}

double gait_phase(double t_in_step_s, double t_ssp_s) {
  if (!(t_ssp_s > 0.0) || !std::isfinite(t_ssp_s)) return 1.0;
  return clamp_phase(t_in_step_s / t_ssp_s);
}

OutputTargets gait_outputs(const GaitParams& params, double t_in_step_s, double x_sw_plus_m,
                           double z_sw_plus_m, double z_com_plus_m, double u_m,
                           double pitch_des_rad) {
  OutputTargets out;
  const double t_ssp = params.t_ssp_s;
  out.phase = gait_phase(t_in_step_s, t_ssp);
  // Outside the SSP the clamped targets are constant, so their time derivative is zero.
  const bool running =
      t_ssp > 0.0 && std::isfinite(t_ssp) && t_in_step_s >= 0.0 && t_in_step_s <= t_ssp;
  const double ds_dt = running ? 1.0 / t_ssp : 0.0;

  constexpr Bezier<4> kBlend = horizontal_blend();
  const double b = kBlend.value(out.phase);
  const double db_dt = kBlend.ds(out.phase) * ds_dt;

  out.swing_x_m = (1.0 - b) * x_sw_plus_m + b * u_m;
  out.swing_x_dot_mps = db_dt * (u_m - x_sw_plus_m);
  out.com_z_m = (1.0 - b) * z_com_plus_m + b * params.z0_m;
  out.com_z_dot_mps = db_dt * (params.z0_m - z_com_plus_m);

  const Bezier<5> bv = swing_z_bezier(z_sw_plus_m, params.swing_height_m, params.swing_z_end_m);
  out.swing_z_m = bv.value(out.phase);
  out.swing_z_dot_mps = bv.ds(out.phase) * ds_dt;

  out.pitch_rad = pitch_des_rad;
  out.pitch_dot_radps = 0.0;
  return out;
}

}  // namespace stride::control
