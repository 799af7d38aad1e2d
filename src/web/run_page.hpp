// The animated run page of a run folder: the side view of the robot recomputed from the log with
// the planar model of the run's own robot description, plus the main signals, as JSON filled into
// the page template that esbuild bundled at build time (tools/web/runpage/). One HTML file, no
// network at view time.
#pragma once

#include <filesystem>
#include <string>

namespace stride::web {

struct RunPageOptions {
  double rate_hz = 50.0;  ///< samples per second of the page's data
};

/// The page's data object (JSON text) of the run folder `run_dir` (config.yaml, cycles.csv,
/// optional summary.json). Throws std::runtime_error / config::ConfigError naming file and reason.
std::string run_page_json(const std::filesystem::path& run_dir, const RunPageOptions& options);

/// Fills `json` into the template text at its data placeholder (escaping "</").
std::string fill_run_page(const std::string& template_html, const std::string& json);

/// The bundled template: the build tree's (compile definition), else next to the executable.
/// Throws std::runtime_error when it is missing (node/esbuild were not there at build time).
std::string load_run_page_template();

/// run_page_json + fill_run_page + write to `out_file`; returns the bytes written.
std::size_t write_run_page(const std::filesystem::path& run_dir,
                           const std::filesystem::path& out_file, const RunPageOptions& options);

}  // namespace stride::web
