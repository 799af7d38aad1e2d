// The `stride` command-line tool: the table of its commands. Each command's options are
// described in app/args.cpp; cli::run_stride dispatches, answers help and --version, and prints
// usage errors the same way for every command.
#include <iostream>
#include <string>
#include <vector>

#include "app/args.hpp"
#include "app/cli.hpp"
#include "app/commands.hpp"

int main(int argc, char** argv) {
  using namespace stride::app;
  // In the order `stride help` lists them.
  const std::vector<cli::Command> commands = {
      {"sim", sim_command(), cmd_sim},
      {"view", view_command(), cmd_view},
      {"render", render_command(), cmd_render},
      {"bench", bench_command(), cmd_bench},
      {"bench dds", bench_dds_command(), cmd_bench_dds},
      {"sweep", sweep_command(), cmd_sweep},
      {"evaluate", evaluate_command(), cmd_evaluate},
      {"report", report_command(), cmd_report},
      {"page", page_command(), cmd_page},
      {"serve", serve_command(), cmd_serve},
      {"node", node_command(), cmd_node},
      {"launch", launch_command(), cmd_launch},
      {"topic", topic_command(), cmd_topic},
      {"log", log_command(), cmd_log},
      {"hw", hw_command(), cmd_hw},
  };
  return cli::run_stride(commands, std::vector<std::string>(argv + 1, argv + argc), std::cout,
                         std::cerr);
}
