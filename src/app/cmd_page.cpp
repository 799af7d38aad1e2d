// `stride page <run-dir> [--out FILE] [--rate HZ]` and `stride serve <dir> [--port N] [--host A]`.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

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

double parse_number(const std::string& opt, const std::string& text, double min, double max) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= min && v <= max)) {
    throw config::ConfigError(opt + " " + text + ": expected a number in [" + std::to_string(min) +
                              ", " + std::to_string(max) + "]");
  }
  return v;
}

}  // namespace

int cmd_page(const std::vector<std::string>& args) {
  constexpr const char* kUsage = "usage: stride page <run-dir> [--out FILE] [--rate HZ]";
  try {
    std::string dir, out;
    web::RunPageOptions opt;
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw config::ConfigError(a + ": needs a value (" + kUsage + ")");
        return args[++i];
      };
      if (a == "--out") {
        out = value();
      } else if (a == "--rate") {
        opt.rate_hz = parse_number(a, value(), 1.0, 1000.0);
      } else if (a.starts_with("--")) {
        throw config::ConfigError(a + ": unknown option (" + kUsage + ")");
      } else if (dir.empty()) {
        dir = a;
      } else {
        throw config::ConfigError(a + ": unexpected argument (one run folder per page)");
      }
    }
    if (dir.empty()) throw config::ConfigError(std::string("missing <run-dir> (") + kUsage + ")");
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
  constexpr const char* kUsage = "usage: stride serve <dir> [--port N] [--host ADDR]";
  try {
    std::string dir, host = "127.0.0.1";
    int port = 8000;
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw config::ConfigError(a + ": needs a value (" + kUsage + ")");
        return args[++i];
      };
      if (a == "--port") {
        const double p = parse_number(a, value(), 0, 65535);
        if (p != static_cast<int>(p)) throw config::ConfigError("--port: expected an integer");
        port = static_cast<int>(p);
      } else if (a == "--host") {
        host = value();
      } else if (a.starts_with("--")) {
        throw config::ConfigError(a + ": unknown option (" + kUsage + ")");
      } else if (dir.empty()) {
        dir = a;
      } else {
        throw config::ConfigError(a + ": unexpected argument (one folder)");
      }
    }
    if (dir.empty()) throw config::ConfigError(std::string("missing <dir> (") + kUsage + ")");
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
