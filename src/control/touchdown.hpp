// When the swing foot has landed: the foot switch, checked against the leg's kinematics, with
// two fallbacks that need no switch. Shared by every walking controller of the project, so a
// stuck or chattering switch meets the same rules whichever controller is compared.
// Plain C++ (no model, no allocation); heights are the swing foot's contact point above the
// stance foot's, from the joint encoders and the estimated pitch.
#pragma once

#include <cstdint>

namespace stride::control {

struct TouchdownParams {
  double min_phase = 0.5;      ///< a switch closure counts from this fraction of the nominal step
  double timeout_phase = 1.5;  ///< the stance switches anyway at this fraction of the planned step
  /// A closure counts only with the foot at most this high: a switch that closes in the air
  /// (stuck closed, chatter) is not a touchdown.
  double switch_height_max_m = 0.015;
  /// After the planned end, the foot this far above its still-descending target is held by the
  /// ground: a touchdown without the switch (0: off).
  double blocked_margin_m = 0.01;
};

enum class TouchdownCause : std::uint8_t { kNone = 0, kSwitch, kBlocked, kTimeout };

/// One step's touchdown test. A closure counts only after the switch was seen open in the step:
/// a touchdown is the line going from open to closed, so a switch stuck closed from lift-off on
/// falls to the fallbacks instead of ending every step at min_phase.
class TouchdownDetector {
 public:
  /// At the start of every step (the new swing foot's switch is still closed from its stance).
  void begin_step() { seen_open_ = false; }
  /// t_phase: time since the step began; t_nominal: the nominal step; t_end: the planned end of
  /// this step (<= t_nominal when shortened); swing_z_target_m: the swing height the controller
  /// asked for at the previous tick (it keeps descending after t_end).
  TouchdownCause update(const TouchdownParams& p, double t_phase, double t_nominal, double t_end,
                        bool switch_closed, double swing_z_m, double swing_z_target_m);
  /// Touchdowns per cause since construction (for logs and tests).
  long count(TouchdownCause c) const { return counts_[static_cast<int>(c)]; }

 private:
  bool seen_open_ = false;
  long counts_[4] = {0, 0, 0, 0};
};

}  // namespace stride::control
