#include "registry/registry.hpp"

#include <stdexcept>

namespace stride::registry {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

void Registry::add_controller(std::string type, ControllerFactory make) {
  for (const auto& e : controllers_) {
    if (e.type == type)
      throw std::invalid_argument("controller type " + type + " registered twice");
  }
  controllers_.push_back({std::move(type), std::move(make)});
}

void Registry::add_backend(std::string kind, std::string section, BackendFactory make,
                           SectionCheck check) {
  for (const auto& e : backends_) {
    if (e.kind == kind) throw std::invalid_argument("back-end kind " + kind + " registered twice");
  }
  backends_.push_back({std::move(kind), std::move(section), std::move(make), std::move(check)});
}

std::unique_ptr<Controller> Registry::make_controller(std::string_view type,
                                                      const ControllerContext& context) const {
  for (const auto& e : controllers_) {
    if (e.type == type) return e.make(context);
  }
  context.section.fail("type", "'" + std::string(type) + "' is not a controller type (known: " +
                                   join(controller_types()) + ")");
}

std::unique_ptr<Backend> Registry::make_backend(std::string_view kind,
                                                const BackendContext& context) const {
  for (const auto& e : backends_) {
    if (e.kind == kind) return e.make(context);
  }
  throw config::ConfigError("'" + std::string(kind) +
                            "' is not a back-end kind (known: " + join(backend_kinds()) + ")");
}

void Registry::check_backend_sections(const BackendContext& context) const {
  for (const auto& e : backends_) {
    if (e.check && context.config.has(e.section)) e.check(context);
  }
}

std::vector<std::string> Registry::controller_types() const {
  std::vector<std::string> out;
  for (const auto& e : controllers_) out.push_back(e.type);
  return out;
}

std::vector<std::string> Registry::backend_kinds() const {
  std::vector<std::string> out;
  for (const auto& e : backends_) out.push_back(e.kind);
  return out;
}

}  // namespace stride::registry
