// `stride sweep`: declared here rather than in commands.hpp so the sweep stays in its own files.
#pragma once

#include <string>
#include <vector>

namespace stride::app {

/// `stride sweep <sweep.yaml> [--out DIR] [--jobs N] [--shard I/N] [--no-log] [--dry-run]
/// [--collect]`; exit code 0 all cells have a result, 1 some cell's child failed, 2 bad input,
/// 130 interrupted. See docs/sweep.md.
int cmd_sweep(const std::vector<std::string>& args);

}  // namespace stride::app
