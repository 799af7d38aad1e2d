// `stride page <run-dir> [--out FILE] [--rate HZ]` and `stride serve <dir> [--port N] [--host A]`.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "config/config.hpp"
#include "web/http_server.hpp"
#include "web/run_page.hpp"

namespace stride::app {
namespace {

namespace fs = std::filesystem;

// The one flag a signal handler may set; the serve loop polls it.
std::atomic<bool> g_serve_stop{false};
extern "C" void on_serve_signal(int) { g_serve_stop.store(true); }

}  // namespace

int cmd_page(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const PageArgs parsed = parse_page_args(args);
  const std::string& dir = parsed.run_dir;
  const std::string& out = parsed.out;
  const web::RunPageOptions& opt = parsed.options;
  try {
    if (!fs::is_directory(dir)) throw config::ConfigError(dir + ": no such directory");
    const fs::path out_file = out.empty() ? fs::path(dir) / "report" / "run.html" : fs::path(out);
    const std::size_t bytes = web::write_run_page(dir, out_file, opt);
    std::printf("run page: %s (%.0f kB)\n", out_file.c_str(), static_cast<double>(bytes) / 1e3);
    return 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride page: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride page: %s\n", e.what());
    return 2;
  }
}

int cmd_serve(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const ServeArgs parsed = parse_serve_args(args);
  const std::string& dir = parsed.dir;
  const std::string& host = parsed.host;
  const int port = parsed.port;
  try {
    if (!fs::is_directory(dir)) throw config::ConfigError(dir + ": no such directory");
    web::StaticServer server(dir, host, port);
    struct sigaction sa {};
    sa.sa_handler = on_serve_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    const bool v6 = host.find(':') != std::string::npos;
    std::printf("serving %s at http://%s%s%s:%d/ (Ctrl-C stops)\n", fs::canonical(dir).c_str(),
                v6 ? "[" : "", host.c_str(), v6 ? "]" : "", server.port());
    std::fflush(stdout);
    server.serve(g_serve_stop);
    std::printf("stopped\n");
    return 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride serve: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride serve: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
