#include "hw/register_backend.hpp"

namespace stride::hw {

HwParams hw_params_of(const registry::BackendContext& c) {
  HwParams p = parse_hw_params(c.config.section("hw"));
  p.gravity_mps2 = c.gravity_mps2;
  return p;
}

std::unique_ptr<HardwareRobot> make_hardware_robot(const registry::BackendContext& c) {
  const HwParams p = hw_params_of(c);
  return std::make_unique<HardwareRobot>(p, c.robot,
                                         HardwareOptions{c.dry_run, 1.0 / c.control_period_s},
                                         open_sensors(p, DeviceFactory::linux_devices()));
}

void register_backend(registry::Registry& registry) {
  registry.add_backend(
      "hw", "hw",
      [](const registry::BackendContext& c) -> std::unique_ptr<Backend> {
        return make_hardware_robot(c);
      },
      [](const registry::BackendContext& c) { hw_params_of(c); });
}

}  // namespace stride::hw
