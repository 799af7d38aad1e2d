// `stride view <scenario>`: the scenario in a live window, in real time, with the keyboard on
// the desired speed and the pushes (docs/viewer.md).
#include <cstdio>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/video_command.hpp"
#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "render/viewer.hpp"
#include "runtime/loop.hpp"
#include "runtime/scenario.hpp"
#include "sim/register_backend.hpp"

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
    const registry::Registry registry = builtin::make_registry();
    builtin::validate(registry, scenario);
    options.title = "stride view: " + scenario.name;
    render::ViewerWindow window(pics, options);
    const double period_s = 1.0 / scenario.control_rate_hz;
    int resets = 0;
    for (;;) {
      const std::unique_ptr<sim::MujocoBackend> backend =
          sim::make_mujoco_backend(builtin::backend_context(scenario));
      const std::unique_ptr<Controller> controller = builtin::make_controller(registry, scenario);
      window.attach(*backend, *controller, period_s);
      CycleSink* sinks[] = {&window};
      const StopSource* stops[] = {&window};
      runtime::RunOptions run;
      run.pacer = &window;
      run.stop_sources = stops;
      run.sinks = sinks;
      runtime::run(scenario, *backend, *controller, run);
      // Stopped by a request, or ended: then the window waits for one.
      const render::ViewerRequest request = window.idle();
      window.detach();
      if (request == render::ViewerRequest::kQuit) break;
      ++resets;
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
