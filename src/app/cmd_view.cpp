// `stride view <scenario>`: the scenario in a live window, in real time, with the keyboard on
// the desired speed and the pushes (docs/viewer.md).
#include <cstdio>
#include <stdexcept>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "app/video_command.hpp"
#include "config/config.hpp"
#include "render/viewer.hpp"
#include "runtime/loop.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {

int cmd_view(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const ViewArgs parsed = parse_view_args(args);
  const std::string& scenario_arg = parsed.scenario;
  const std::vector<runtime::Override>& sets = parsed.sets;
  const PictureOptions& pictures = parsed.pictures;
  render::ViewerOptions options;
  if (parsed.exit_after_s) options.exit_after_s = *parsed.exit_after_s;
  try {
    const render::PictureSettings pics = load_pictures(pictures);
    const runtime::Scenario scenario =
        runtime::load_scenario(runtime::resolve_scenario(scenario_arg), sets);
    if (scenario.controller_type != "hlip") {
      // The viewer's speed keys drive WalkingController::set_velocity_desired().
      throw config::ConfigError(scenario_arg + ": controller.type " + scenario.controller_type +
                                ": stride view runs the H-LIP controller only (use stride sim)");
    }
    options.title = "stride view: " + scenario.name;
    render::ViewerWindow window(pics, options);
    const double period_s = 1.0 / scenario.controller.rate_hz;
    int resets = 0;
    for (;;) {
      sim::MujocoBackend backend(scenario.robot, scenario.sim, scenario.seed);
      control::WalkingController controller(scenario.robot, scenario.controller);
      runtime::MetricsAccumulator metrics(scenario.robot.total_mass_kg(),
                                          scenario.robot.motor.voltage_limit_V, period_s,
                                          scenario.sim.mjcf.gravity_mps2);
      runtime::LoopOptions loop;
      loop.duration_s = scenario.duration_s;
      loop.stop_at_s = scenario.stop_at_s;
      CycleLog* logs[] = {&window};
      window.attach(backend, controller, period_s);
      try {
        runtime::run_lockstep(backend, controller, loop, metrics, logs);
        window.idle();
      } catch (const render::ViewerReset&) {
        window.detach();
        ++resets;
        continue;
      } catch (const render::ViewerQuit&) {
        window.detach();
        break;
      }
    }
    std::printf("stride view: quit at t = %.3f s simulated (%d resets), v desired %.3f m/s\n",
                window.sim_time_s(), resets, window.velocity_desired_mps());
    return 0;
  } catch (const render::NoDisplayError& e) {
    std::fprintf(stderr, "stride view: %s\n", e.what());
    return 2;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride view: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride view: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
