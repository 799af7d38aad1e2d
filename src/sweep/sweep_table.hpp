// The state of a sweep's cell folders and the table that merges them (table.csv, table.json).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "sweep/sweep_spec.hpp"

namespace stride::sweep {

enum class CellState {
  kMissing,  ///< no folder
  kDone,     ///< summary.json and a config.yaml equal to the cell's: not rerun
  kFailed,   ///< the child of exactly this cell ended without a summary (exit code recorded)
  kStale,    ///< a folder from another configuration or an interrupted run
};

struct CellStatus {
  CellState state = CellState::kMissing;
  int exit_code = -1;  ///< for kDone and kFailed
};

/// Writes `text` to a temporary file beside `path` and renames it over `path`, so a reader (or a
/// shard finishing at the same time) never sees a torn file. Throws std::runtime_error.
void write_atomically(const std::filesystem::path& path, const std::string& text);

/// DIR/cells/<id>
std::filesystem::path cell_dir(const std::filesystem::path& sweep_dir, const Cell& cell);

/// Looks at a cell's folder. Resumption rests on this: a cell is done only if its folder holds
/// a summary and the resolved configuration this sweep would run, text for text.
CellStatus cell_status(const Cell& cell, const std::filesystem::path& dir);

/// Writes cell.json (exit code and the child's inputs) after the child exits, so the table has
/// the exit code of cells that left no summary and of those that did.
void write_cell_record(const Cell& cell, const std::filesystem::path& dir, int exit_code);

struct TableCounts {
  std::size_t rows = 0;     ///< cells in the table (done or failed)
  std::size_t missing = 0;  ///< cells of the grid without a result (not run, stale, interrupted)
};

/// Merges the result of every cell of `cells` found under `sweep_dir` into sweep_dir/table.csv
/// and sweep_dir/table.json (each written to a temporary file and renamed, so shards finishing
/// together cannot leave a torn table). Rows in grid order; columns `cell`, `scenario`, `seed`,
/// one per parameter (its dotted key), `exit_code`, then the union of the cells' scalar
/// summary.json keys (nested objects flattened with dots), sorted.
TableCounts write_table(const Spec& spec, const std::vector<Cell>& cells,
                        const std::filesystem::path& sweep_dir);

}  // namespace stride::sweep
