// Foot contact switches: a digital input behind an interface (libgpiod on the Pi, a fake line in
// tests), and a debouncer.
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

/// A pressed/released state that changes only after the raw input has held its new value for
/// debounce_s (both edges). The first sample is taken as is.
class Debouncer {
 public:
  explicit Debouncer(double debounce_s) : debounce_s_(debounce_s) {}
  bool update(bool raw, double t_s);
  bool state() const { return state_; }

 private:
  double debounce_s_;
  bool started_ = false;
  bool state_ = false;
  bool candidate_ = false;
  double since_s_ = 0.0;
};

}  // namespace stride::hw
