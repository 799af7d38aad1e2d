// `stride view <scenario>`: the scenario in a live window, in real time, with the keyboard on
// the desired speed and the pushes (docs/viewer.md).
#include <cstdio>
#include <stdexcept>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "app/pictures.hpp"
#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "render/viewer.hpp"
#include "runtime/loop.hpp"
#include "runtime/scenario.hpp"
#include "sim/register_backend.hpp"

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
