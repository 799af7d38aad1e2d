#include "hw/gpio_input.hpp"

#include <gpiod.hpp>
#include <system_error>

#include "hw/serial_port.hpp"  // DeviceError

namespace stride::hw {

namespace {

class GpiodLine final : public GpioInput {
 public:
  explicit GpiodLine(const GpioLineOptions& o)
      : name_(o.chip + " line " + std::to_string(o.line) + " (" + o.label + ")") {
    try {
      chip_.open(o.chip, gpiod::chip::OPEN_LOOKUP);
    } catch (const std::exception& e) {
      throw DeviceError(name_ + ": cannot open GPIO chip: " + e.what() +
                        " (is this a Raspberry Pi? see docs/hardware.md)");
    }
    try {
      line_ = chip_.get_line(o.line);
      gpiod::line_request req;
      req.consumer = "stride";
      req.request_type = gpiod::line_request::DIRECTION_INPUT;
      if (o.active_low) req.flags |= gpiod::line_request::FLAG_ACTIVE_LOW;
      if (o.bias == "pull_down") req.flags |= gpiod::line_request::FLAG_BIAS_PULL_DOWN;
      if (o.bias == "pull_up") req.flags |= gpiod::line_request::FLAG_BIAS_PULL_UP;
      if (o.bias == "disable") req.flags |= gpiod::line_request::FLAG_BIAS_DISABLE;
      line_.request(req);
    } catch (const std::exception& e) {
      throw DeviceError(name_ + ": cannot request the line as input: " + e.what());
    }
  }
  ~GpiodLine() override {
    try {
      if (line_.is_requested()) line_.release();
    } catch (...) {
    }
  }
  const std::string& name() const override { return name_; }
  bool read(bool& pressed) noexcept override {
    try {
      pressed = line_.get_value() != 0;
      return true;
    } catch (const std::exception& e) {
      error_ = e.what();
      return false;
    }
  }
  const std::string& last_error() const override { return error_; }

 private:
  std::string name_;
  std::string error_;
  gpiod::chip chip_;
  gpiod::line line_;
};

}  // namespace

std::unique_ptr<GpioInput> open_gpiod_line(const GpioLineOptions& options) {
  return std::make_unique<GpiodLine>(options);
}

}  // namespace stride::hw
