#include "builtin/builtin.hpp"

#include "control/register_controllers.hpp"
#include "controllers/register_controllers.hpp"
#include "hw/register_backend.hpp"
#include "policy/policy_controller.hpp"
#include "pyctl/register_controller.hpp"
#include "sim/register_backend.hpp"

namespace stride::builtin {

registry::Registry make_registry() {
  registry::Registry r;
  control::register_controllers(r);
  examples::register_controllers(r);
  pyctl::register_controller(r);
  policy::register_controllers(r);
  sim::register_backend(r);
  hw::register_backend(r);
  return r;
}

registry::BackendContext backend_context(const runtime::Scenario& s, bool dry_run) {
  return {s.config, s.robot, s.gravity_mps2, s.seed, 1.0 / s.control_rate_hz, dry_run};
}

std::unique_ptr<Controller> make_controller(const registry::Registry& registry,
                                            const runtime::Scenario& s) {
  return registry.make_controller(s.controller_type,
                                  {s.robot, s.config.section("controller"), &s.config});
}

void validate(const registry::Registry& registry, const runtime::Scenario& s) {
  make_controller(registry, s);
  registry.check_backend_sections(backend_context(s));
  s.config.check_all_used();
}

Built build(const registry::Registry& registry, const runtime::Scenario& s,
            std::string_view backend_kind, bool dry_run) {
  validate(registry, s);
  Built b;
  b.controller = make_controller(registry, s);
  b.backend = registry.make_backend(backend_kind, backend_context(s, dry_run));
  return b;
}

runtime::RunOutput run_simulation(const runtime::Scenario& s, const std::filesystem::path& out_dir,
                                  std::span<CycleSink* const> sinks) {
  const registry::Registry registry = make_registry();
  Built b = build(registry, s, "sim");
  std::unique_ptr<runtime::RunFolder> folder;
  if (!out_dir.empty()) folder = std::make_unique<runtime::RunFolder>(out_dir, s);
  runtime::RunOptions options;
  options.folder = folder.get();
  options.sinks = sinks;
  runtime::RunOutput out = runtime::run(s, *b.backend, *b.controller, options);
  if (folder) folder->finish(out.summary);
  return out;
}

}  // namespace stride::builtin
