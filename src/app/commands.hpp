// Sub-commands of the `stride` tool. Each returns the process exit code.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace stride::app {

int cmd_sim(const std::vector<std::string>& args);
int cmd_bench(const std::vector<std::string>& args);
int cmd_report(const std::vector<std::string>& args);
int cmd_hw(const std::vector<std::string>& args);

/// A scenario argument: an existing file, or a name under config/scenarios/ (the working
/// directory's, then the source tree's). Throws config::ConfigError listing the known names.
std::filesystem::path resolve_scenario(const std::string& arg);

}  // namespace stride::app
