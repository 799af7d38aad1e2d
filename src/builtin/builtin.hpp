// What stride ships, put together: the registry with every built-in controller and back-end, and
// the helpers that build a run from a scenario through it. This is the one place that knows the
// concrete libraries (control, examples, sim, hw); the runtime below it knows only interfaces.
#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <string_view>

#include "registry/registry.hpp"
#include "runtime/run_folder.hpp"
#include "runtime/scenario.hpp"

namespace stride::builtin {

/// Controllers "hlip" (control/) and "raibert" (examples/); back-ends "sim" and "hw".
registry::Registry make_registry();

/// The factory context of a scenario's back-end.
registry::BackendContext backend_context(const runtime::Scenario& scenario, bool dry_run = true);

/// The scenario's controller (`controller.type`).
std::unique_ptr<Controller> make_controller(const registry::Registry& registry,
                                            const runtime::Scenario& scenario);

/// Reads every section the registry knows (the controller, each back-end's) and then rejects
/// any key nobody read, so a typo anywhere in the tree fails before a run starts. Throws
/// config::ConfigError naming file, key and the allowed range.
void validate(const registry::Registry& registry, const runtime::Scenario& scenario);

struct Built {
  std::unique_ptr<Backend> backend;
  std::unique_ptr<Controller> controller;
};
/// The scenario's controller and a `backend_kind` back-end, after validate().
Built build(const registry::Registry& registry, const runtime::Scenario& scenario,
            std::string_view backend_kind, bool dry_run = true);

/// `stride sim` without the command line: the scenario on the simulated robot, its run folder in
/// `out_dir` (empty: none), `sinks` attached after the folder's.
runtime::RunOutput run_simulation(const runtime::Scenario& scenario,
                                  const std::filesystem::path& out_dir,
                                  std::span<CycleSink* const> sinks = {});

}  // namespace stride::builtin
