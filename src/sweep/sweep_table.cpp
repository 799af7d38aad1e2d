#include "sweep/sweep_table.hpp"

#include <unistd.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace stride::sweep {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

// Columns the sweep itself provides; summary.json's own `scenario` and `seed` repeat them.
const std::set<std::string> kFixedColumns = {"cell", "scenario", "seed", "exit_code"};

bool read_text(const fs::path& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

json read_json(const fs::path& path) {
  std::string text;
  if (!read_text(path, text)) return json();
  return json::parse(text, nullptr, /*allow_exceptions=*/false);
}

// What identifies a child's input in cell.json: the scenario file and the ordered overrides.
json cell_inputs(const Cell& cell) {
  json overrides = json::array();
  for (const auto& o : cell.overrides) overrides.push_back({o.key, o.value});
  return {{"scenario_path", cell.scenario->path.string()}, {"overrides", overrides}};
}

// Scalars of a (nested) summary, keys joined with dots; lists are not table cells, nor is
// `windows`: it says what each family of metrics averages over, the same text in every cell.
void flatten(const json& j, const std::string& prefix, std::map<std::string, json>& out) {
  for (const auto& [key, value] : j.items()) {
    if (prefix.empty() && key == "windows") continue;
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      flatten(value, name, out);
    } else if (!value.is_array()) {
      out[name] = value;
    }
  }
}

// A parameter value in JSON: a number or boolean when its YAML text is one, else the text.
json parameter_json(const std::string& text) {
  const json parsed = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (parsed.is_number() || parsed.is_boolean()) return parsed;
  return text;
}

std::string csv_field(const json& v) {
  if (v.is_null()) return "";
  const std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string quoted = "\"";
  for (const char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, path);
}

fs::path cell_dir(const fs::path& sweep_dir, const Cell& cell) {
  return sweep_dir / "cells" / cell.id;
}

CellStatus cell_status(const Cell& cell, const fs::path& dir) {
  CellStatus status;
  if (!fs::exists(dir)) return status;
  status.state = CellState::kStale;
  const json record = read_json(dir / "cell.json");
  const bool record_matches = record.is_object() && record.contains("exit_code") &&
                              record["exit_code"].is_number_integer() &&
                              record.value("inputs", json()) == cell_inputs(cell);
  const json summary = read_json(dir / "summary.json");
  std::string config;
  if (summary.is_object() && read_text(dir / "config.yaml", config) && config == cell.config_yaml) {
    status.state = CellState::kDone;
    // A folder written by `stride sim` itself has no cell.json: its exit code follows the
    // outcome (`fell` in folders written before there was one), as `stride sim`'s does.
    const bool walked = summary.contains("outcome") ? summary["outcome"] == "walked"
                                                    : !summary.value("fell", false);
    status.exit_code = record_matches ? record["exit_code"].get<int>() : (walked ? 0 : 1);
  } else if (record_matches && !summary.is_object()) {
    status.state = CellState::kFailed;
    status.exit_code = record["exit_code"].get<int>();
  }
  return status;
}

void write_cell_record(const Cell& cell, const fs::path& dir, int exit_code) {
  const json record = {{"cell", cell.id}, {"exit_code", exit_code}, {"inputs", cell_inputs(cell)}};
  write_atomically(dir / "cell.json", record.dump(2) + "\n");
}

TableCounts write_table(const Spec& spec, const std::vector<Cell>& cells, const fs::path& dir) {
  TableCounts counts;
  std::vector<ordered_json> rows;
  std::set<std::string> summary_columns;  // sorted: the same column order whichever cells exist
  std::vector<std::map<std::string, json>> summaries;
  for (const auto& cell : cells) {
    const fs::path cdir = cell_dir(dir, cell);
    const CellStatus status = cell_status(cell, cdir);
    if (status.state != CellState::kDone && status.state != CellState::kFailed) {
      ++counts.missing;
      continue;
    }
    ordered_json row;
    row["cell"] = cell.id;
    row["scenario"] = cell.scenario->label;
    row["seed"] = cell.seed;
    for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
      row[spec.parameters[k].key] = parameter_json(cell.values[k]);
    }
    row["exit_code"] = status.exit_code;
    std::map<std::string, json> flat;
    if (status.state == CellState::kDone) flatten(read_json(cdir / "summary.json"), "", flat);
    for (auto it = flat.begin(); it != flat.end();) {
      if (kFixedColumns.count(it->first) || row.contains(it->first)) {
        it = flat.erase(it);
      } else {
        summary_columns.insert(it->first);
        ++it;
      }
    }
    rows.push_back(std::move(row));
    summaries.push_back(std::move(flat));
  }
  counts.rows = rows.size();

  std::vector<std::string> columns = {"cell", "scenario", "seed"};
  for (const auto& p : spec.parameters) columns.push_back(p.key);
  columns.push_back("exit_code");
  columns.insert(columns.end(), summary_columns.begin(), summary_columns.end());

  ordered_json table;
  table["sweep"] = spec.name;
  table["columns"] = columns;
  table["rows"] = ordered_json::array();
  std::string csv;
  // One join for header and rows (GCC 12 warns falsely on `"," + std::string` here).
  auto append_line = [&csv](const std::vector<std::string>& fields) {
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (c > 0) csv += ',';
      csv += fields[c];
    }
    csv += '\n';
  };
  std::vector<std::string> fields;
  for (const auto& name : columns) fields.push_back(csv_field(name));
  append_line(fields);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    ordered_json full = rows[r];
    for (const auto& name : summary_columns) {
      const auto it = summaries[r].find(name);
      full[name] = it == summaries[r].end() ? ordered_json() : ordered_json(it->second);
    }
    fields.clear();
    for (const auto& name : columns) fields.push_back(csv_field(json(full[name])));
    append_line(fields);
    table["rows"].push_back(std::move(full));
  }
  fs::create_directories(dir);
  write_atomically(dir / "table.csv", csv);
  write_atomically(dir / "table.json", table.dump(2) + "\n");
  return counts;
}

}  // namespace stride::sweep
