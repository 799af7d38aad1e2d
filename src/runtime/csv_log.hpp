// Per-cycle CSV log of a run: one row per control cycle, header names every column with its unit.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "core/interfaces.hpp"
#include "core/types.hpp"

namespace stride::runtime {

/// Writes `cycles.csv`. Rows are formatted into a fixed buffer (no allocation per row).
class CsvLog final : public CycleLog {
 public:
  /// Opens `path` for writing; throws std::runtime_error naming the path on failure.
  explicit CsvLog(const std::string& path);
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  void write(const Observation& obs, const JointCommand& cmd, const ControllerState& st,
             const Diagnostics* diag) override;
  /// The header line (column names), also used by tests and readers.
  static std::string header();

 private:
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> buffer_;  // stdio buffer, owned so several logs can coexist
};

}  // namespace stride::runtime
