// Foot contact switches: a digital input behind an interface (libgpiod on the Pi, a fake line in
// tests). The debouncer is the host's processing, shared with the simulation (sensing/).
#pragma once

#include <memory>
#include <string>

namespace stride::hw {

class GpioInput {
 public:
  virtual ~GpioInput() = default;
  /// "gpiochip0 line 16 (right foot)", for messages.
  virtual const std::string& name() const = 0;
  /// The logical level (active-low already applied); false on error (reason in last_error()).
  virtual bool read(bool& pressed) noexcept = 0;
  virtual const std::string& last_error() const = 0;
};

struct GpioLineOptions {
  std::string chip = "gpiochip0";
  int line = 0;
  std::string label = "foot";
  bool active_low = false;
  std::string bias = "pull_down";  ///< pull_down | pull_up | disable | as_is
};

/// libgpiod v1.6 (libgpiodcxx): requests the line as an input with the given bias.
/// Throws DeviceError naming chip and line (no chip, line busy, bias unsupported).
std::unique_ptr<GpioInput> open_gpiod_line(const GpioLineOptions& options);

}  // namespace stride::hw
