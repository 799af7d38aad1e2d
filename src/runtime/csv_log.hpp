// Per-cycle CSV log of a run: one row per control cycle, the header names every column with its
// unit. The columns every run has come first, then the controller's telemetry, then the
// back-end's, under the names they declare.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/interfaces.hpp"

namespace stride::runtime {

/// Writes `cycles.csv`. Rows are formatted with std::to_chars into a fixed buffer (no allocation
/// per row); numbers read back exactly as printf's "%.9g" would print them.
class CsvLog final : public CycleSink {
 public:
  /// Opens `path` for writing; throws std::runtime_error naming the path on failure.
  explicit CsvLog(const std::string& path);
  ~CsvLog() override;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  /// Writes the header line (core columns + telemetry names).
  void begin(const TelemetryNames& names) override;
  void write(const CycleRecord& record) override;
  /// Flushes and closes; throws std::runtime_error naming the path on a write error.
  void end() override;

  /// The columns every run has, in order (what header() starts with).
  static std::vector<std::string> core_columns();
  /// The full header line (no newline) for a run with these telemetry names.
  static std::string header(const TelemetryNames& names);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> buffer_;  // stdio buffer, owned so several logs can coexist
};

}  // namespace stride::runtime
