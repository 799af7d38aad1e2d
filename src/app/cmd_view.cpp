// `stride view <scenario>`: the scenario in a live window, in real time, with the keyboard on
// the desired speed and the pushes (docs/viewer.md).
#include <cstdio>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/video_command.hpp"
#include "config/config.hpp"
#include "render/viewer.hpp"
#include "runtime/loop.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {

int cmd_view(const std::vector<std::string>& args) {
  std::string scenario_arg;
  std::vector<runtime::Override> sets;
  PictureOptions pictures;
  render::ViewerOptions options;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw config::ConfigError(a + ": needs a value");
        return args[++i];
      };
      if (a == "--duration") {
        sets.push_back({"scenario.duration_s", value(), "--duration"});
      } else if (a == "--seed") {
        sets.push_back({"scenario.seed", value(), "--seed"});
      } else if (a == "--exit-after") {
        const std::string v = value();
        std::size_t used = 0;
        try {
          options.exit_after_s = std::stod(v, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != v.size() || !(options.exit_after_s >= 0.0)) {
          throw config::ConfigError("--exit-after " + v + ": expected seconds >= 0");
        }
      } else if (a == "--render-config") {
        pictures.render_config = value();
      } else if (a == "--set") {
        const std::string kv = value();
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) {
          throw config::ConfigError("--set " + kv + ": expected key=value");
        }
        if (render::is_picture_key(kv.substr(0, eq))) {
          pictures.sets.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
        } else {
          sets.push_back({kv.substr(0, eq), kv.substr(eq + 1), "--set"});
        }
      } else if (a.starts_with("--")) {
        throw config::ConfigError(a + ": unknown option (see: stride help)");
      } else if (scenario_arg.empty()) {
        scenario_arg = a;
      } else {
        throw config::ConfigError(a + ": unexpected argument (one scenario)");
      }
    }
    if (scenario_arg.empty()) {
      throw config::ConfigError("missing <scenario.yaml|name> (see: stride help)");
    }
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
