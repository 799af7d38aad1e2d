// The PWM mapping lives with the servo it follows (src/control/servo/pwm_duty.h), because the
// simulation applies exactly the duty this firmware's timers can produce; the firmware uses it
// under its own names.
#pragma once

#include "control/servo/pwm_duty.h"

namespace stride {
namespace firmware {

using servo::bridge_from_duty_e4;
using servo::BridgeCommand;
using servo::duty_e4;
using servo::kPwmPeriodClocks;
using servo::kPwmTop;
using servo::pwm_compare_value;

}  // namespace firmware
}  // namespace stride
