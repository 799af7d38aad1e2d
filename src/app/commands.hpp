// Sub-commands of the `stride` tool. Each returns the process exit code.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace stride::app {

int cmd_sim(const std::vector<std::string>& args);
int cmd_bench(const std::vector<std::string>& args);
int cmd_report(const std::vector<std::string>& args);
// DDS (src/bus): stride node sim|controller, stride launch, stride topic, stride bench dds.
int cmd_node(const std::vector<std::string>& args);
int cmd_launch(const std::vector<std::string>& args);
int cmd_topic(const std::vector<std::string>& args);
int cmd_bench_dds(const std::vector<std::string>& args);
int cmd_log(const std::vector<std::string>& args);
int cmd_view(const std::vector<std::string>& args);
int cmd_render(const std::vector<std::string>& args);
int cmd_page(const std::vector<std::string>& args);   ///< the animated run page
int cmd_serve(const std::vector<std::string>& args);  ///< static file server (127.0.0.1)
int cmd_hw(const std::vector<std::string>& args);
/// `stride sweep <sweep.yaml> [--out DIR] [--jobs N] [--shard I/N] [--no-log] [--dry-run]
/// [--collect]`; exit code 0 all cells have a result, 1 some cell's child failed, 2 bad input,
/// 130 interrupted. See docs/sweep.md.
int cmd_sweep(const std::vector<std::string>& args);
/// `stride evaluate <benchmark.yaml> [--controllers a,b] [--trials N] [--quick] [--out DIR]
/// [--jobs N] [--shard I/N] [--log] [--dry-run] [--collect]`: the benchmark's trials and its
/// scorecard; exit 0 scored, 1 a trial's child failed, 2 bad input, 130 interrupted.
int cmd_evaluate(const std::vector<std::string>& args);

}  // namespace stride::app
