// The `stride` command-line tool.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.hpp"

namespace {

void usage(std::FILE* f) {
  std::fputs(
      "usage: stride <command> [options]\n"
      "\n"
      "commands:\n"
      "  sim <scenario.yaml|name> [--duration S] [--seed N] [--out DIR] [--no-log]\n"
      "                           [--set key=value]...\n"
      "        run a scenario headless in MuJoCo; writes DIR/summary.json, DIR/config.yaml,\n"
      "        DIR/cycles.csv, DIR/log.mcap (default DIR: runs/<scenario name>)\n"
      "        --video FILE.mp4 [--video-size WxH] [--fps N]: also film it offscreen (ffmpeg)\n"
      "  view <scenario.yaml|name> [--duration S] [--seed N] [--set key=value]...\n"
      "                           [--exit-after S]\n"
      "        the scenario live in a window, in real time; keys in docs/viewer.md\n"
      "  render <run-dir> [--out FILE.mp4] [--video-size WxH] [--fps N]\n"
      "        re-simulate a run from its config.yaml and film it (default: <run-dir>/video.mp4)\n"
      "  bench [--json] [--scenario NAME] [--seconds S] [--repetitions N]\n"
      "                           time the controller tick, the closed loop and bare mj_step\n"
      "  sweep <sweep.yaml> [--out DIR] [--jobs N] [--shard I/N] [--no-log] [--dry-run]\n"
      "                           [--collect]\n"
      "        run a grid of scenarios x parameters x seeds in parallel, resumably; writes\n"
      "        DIR/cells/<cell>/, DIR/table.csv, DIR/table.json (default DIR: runs/sweeps/<name>)\n"
      "  report <run-or-sweep-dir> [--out DIR]\n"
      "                           figures (PNG, SVG) and index.html (default DIR: <dir>/report)\n"
      "  node sim|controller <scenario> [--duration S] [--seed N] [--out DIR] [--no-log] "
      "[--real-time]\n"
      "                           [--bus FILE] [--set key=value]... [--set bus.key=value]...\n"
      "        one half of a lockstep run as its own process on DDS (ROS 2 topics, docs/ros2.md);\n"
      "        the sim node writes the run folder (default DIR: runs/<scenario name>)\n"
      "  node hardware <scenario> [--dry-run] [--hw FILE] [node options as above]\n"
      "        the real robot (stride hw) served on the bus for `node controller`\n"
      "  node propellers [--hw FILE] [--out DIR] [--set hw.propellers.key=value]...\n"
      "        the disturbance rig: /stride/propeller_command (force, N) -> thrust, "
      "/stride/push_force\n"
      "        (--out DIR: both topics in DIR/log.mcap)\n"
      "  launch <launch.yaml> [--set key=value]...\n"
      "                           start a set of nodes, stop them all on Ctrl-C or when one fails\n"
      "  topic list|echo <topic>|hz <topic> [--bus FILE] [--set bus.key=value] [--seconds S]\n"
      "                           inspect stride's DDS topics without ROS 2\n"
      "  bench dds [--seconds S] [--rate HZ] [--bus FILE] [--set bus.key=value] [--json]\n"
      "                           DDS latency between two processes: one hop of the observation,\n"
      "                           and the lockstep round trip observation -> joint command\n"
      "  log info <log.mcap>      topics, types, message counts, time range, chunks of a log\n"
      "  log export-csv <log.mcap> [--topic T]... [--out DIR]\n"
      "                           one CSV per topic, fields flattened, units in the column\n"
      "                           names (default DIR: csv/ next to the log)\n"
      "  page <run-dir> [--out FILE] [--rate HZ]\n"
      "                           animated run page: side view replayed from the log with the\n"
      "                           main signals, one HTML file (default: <dir>/report/run.html)\n"
      "  serve <dir> [--port N] [--host ADDR]\n"
      "                           static HTTP file server (default 127.0.0.1:8000)\n"
      "  hw <scenario|check|calibrate> [--dry-run] [--duration S] [--out DIR] [--hw FILE]\n"
      "                           [--set key=value]...\n"
      "        the scenario on the real robot (docs/hardware.md); --dry-run never enables the\n"
      "        motors; check probes every device; calibrate zeroes the encoders at the known\n"
      "        pose and measures the gyro biases (default DIR: runs/<scenario name>_hw)\n"
      "  help                     this text\n"
      "\n"
      "exit codes: 0 ok, 1 the robot fell, 2 bad input (config, arguments, files),\n"
      "            3 a DDS peer went silent (motors to damping)\n",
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
  if (cmd == "bench" && !args.empty() && args[0] == "dds") {
    return stride::app::cmd_bench_dds({args.begin() + 1, args.end()});
  }
  if (cmd == "bench") return stride::app::cmd_bench(args);
  if (cmd == "report") return stride::app::cmd_report(args);
  if (cmd == "sweep") return stride::app::cmd_sweep(args);
  if (cmd == "node") return stride::app::cmd_node(args);
  if (cmd == "launch") return stride::app::cmd_launch(args);
  if (cmd == "topic") return stride::app::cmd_topic(args);
  if (cmd == "log") return stride::app::cmd_log(args);
  if (cmd == "view") return stride::app::cmd_view(args);
  if (cmd == "render") return stride::app::cmd_render(args);
  if (cmd == "page") return stride::app::cmd_page(args);
  if (cmd == "serve") return stride::app::cmd_serve(args);
  if (cmd == "hw") return stride::app::cmd_hw(args);
  std::fprintf(stderr, "stride: unknown command '%s' (try: stride help)\n", cmd.c_str());
  return 2;
}
