// The `stride` command-line tool.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/sweep_command.hpp"

namespace {

void usage(std::FILE* f) {
  std::fputs(
      "usage: stride <command> [options]\n"
      "\n"
      "commands:\n"
      "  sim <scenario.yaml|name> [--duration S] [--seed N] [--out DIR] [--no-log]\n"
      "                           [--set key=value]...\n"
      "        run a scenario headless in MuJoCo; writes DIR/summary.json, DIR/config.yaml,\n"
      "        DIR/cycles.csv (default DIR: runs/<scenario name>)\n"
      "  bench [--json] [--scenario NAME] [--seconds S] [--repetitions N]\n"
      "                           time the controller tick, the closed loop and bare mj_step\n"
      "  sweep <sweep.yaml> [--out DIR] [--jobs N] [--shard I/N] [--no-log] [--dry-run]\n"
      "                           [--collect]\n"
      "        run a grid of scenarios x parameters x seeds in parallel, resumably; writes\n"
      "        DIR/cells/<cell>/, DIR/table.csv, DIR/table.json (default DIR: runs/sweeps/<name>)\n"
      "  report <run-or-sweep-dir> [--out DIR]\n"
      "                           figures (PNG, SVG) and index.html (default DIR: <dir>/report)\n"
      "  hw <scenario|check|calibrate> [--dry-run] [--duration S] [--out DIR] [--hw FILE]\n"
      "                           [--set key=value]...\n"
      "        the scenario on the real robot (docs/hardware.md); --dry-run never enables the\n"
      "        motors; check probes every device; calibrate zeroes the encoders at the known\n"
      "        pose and measures the gyro biases (default DIR: runs/<scenario name>_hw)\n"
      "  help                     this text\n"
      "\n"
      "exit codes: 0 ok, 1 the robot fell, 2 bad input (config, arguments, files)\n",
      f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  if (cmd == "help" || cmd == "--help" || cmd == "-h") {
    usage(stdout);
    return 0;
  }
  if (cmd == "sim") return stride::app::cmd_sim(args);
  if (cmd == "bench") return stride::app::cmd_bench(args);
  if (cmd == "report") return stride::app::cmd_report(args);
  if (cmd == "sweep") return stride::app::cmd_sweep(args);
  if (cmd == "hw") return stride::app::cmd_hw(args);
  std::fprintf(stderr, "stride: unknown command '%s' (try: stride help)\n", cmd.c_str());
  return 2;
}
