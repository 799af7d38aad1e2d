#include "config/config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace stride::config {
namespace {

namespace fs = std::filesystem;

std::string join(std::string_view prefix, std::string_view key) {
  if (prefix.empty()) return std::string(key);
  return std::string(prefix) + "." + std::string(key);
}

std::string format_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

YAML::Node parse_yaml(std::string_view text, const std::string& source) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
}

YAML::Node load_yaml_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_yaml(ss.str(), path.string());
}

void record_leaves(const YAML::Node& node, const std::string& path, const std::string& source,
                   std::map<std::string, std::string>& out) {
  if (node.IsMap()) {
    for (const auto& kv : node)
      record_leaves(kv.second, join(path, kv.first.as<std::string>()), source, out);
  } else if (node.IsSequence() && node.size() > 0 && node[0].IsMap()) {
    // A list of sections (e.g. disturbance schedules): its entries are addressed as path.0, ...
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string item = join(path, std::to_string(i));
      // An empty entry has no leaf to carry its source: it is one itself (Section::list reads it).
      if (node[i].IsMap() && node[i].size() == 0) {
        out[item] = source;
      } else {
        record_leaves(node[i], item, source, out);
      }
    }
  } else {
    out[path] = source;
  }
}

bool is_index(std::string_view key) {
  return !key.empty() && key.size() < 10 &&
         std::all_of(key.begin(), key.end(), [](char c) { return c >= '0' && c <= '9'; });
}

void erase_below(std::map<std::string, std::string>& m, const std::string& path) {
  for (auto it = m.begin(); it != m.end();) {
    if (it->first == path || it->first.rfind(path + ".", 0) == 0) {
      it = m.erase(it);
    } else {
      ++it;
    }
  }
}

// Deep-merges `over` into `base` (maps merge key by key; anything else replaces).
void merge_into(YAML::Node base, const YAML::Node& over, const std::string& path,
                const std::string& source, std::map<std::string, std::string>& sources) {
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    const std::string sub = join(path, key);
    if (base[key] && base[key].IsMap() && kv.second.IsMap()) {
      merge_into(base[key], kv.second, sub, source, sources);
    } else {
      erase_below(sources, sub);
      base[key] = YAML::Clone(kv.second);
      record_leaves(kv.second, sub, source, sources);
    }
  }
}

// Returns `node` with every {include: file, ...overrides} map replaced by the included tree.
YAML::Node resolve(const YAML::Node& node, const std::string& path, const std::string& source,
                   const fs::path& base_dir, std::map<std::string, std::string>& sources,
                   int depth) {
  if (depth > 16) throw ConfigError(source + ": " + path + ": includes nested too deeply");
  if (!node.IsMap()) {
    record_leaves(node, path, source, sources);
    return YAML::Clone(node);
  }
  if (node["include"]) {
    if (!node["include"].IsScalar()) {
      throw ConfigError(source + ": " + join(path, "include") + ": must be a file path");
    }
    const fs::path file = base_dir / node["include"].as<std::string>();
    if (!fs::exists(file)) {
      throw ConfigError(source + ": " + join(path, "include") + ": " + file.string() +
                        ": no such file");
    }
    const YAML::Node loaded = load_yaml_file(file);
    if (!loaded.IsMap()) throw ConfigError(file.string() + ": top level must be a map");
    YAML::Node result = resolve(loaded, path, file.lexically_normal().string(), file.parent_path(),
                                sources, depth + 1);
    YAML::Node overrides(YAML::NodeType::Map);
    for (const auto& kv : node) {
      if (kv.first.as<std::string>() != "include") overrides[kv.first] = kv.second;
    }
    std::map<std::string, std::string> ignored;
    YAML::Node resolved_overrides = resolve(overrides, path, source, base_dir, ignored, depth + 1);
    merge_into(result, resolved_overrides, path, source, sources);
    return result;
  }
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    out[key] = resolve(kv.second, join(path, key), source, base_dir, sources, depth + 1);
  }
  return out;
}

YAML::Node find(const YAML::Node& root, std::string_view dotted) {
  // yaml-cpp's Node::operator= assigns through to the tree; reset() rebinds the handle.
  YAML::Node cur;
  cur.reset(root);
  std::size_t start = 0;
  while (start < dotted.size()) {
    const std::size_t dot = dotted.find('.', start);
    const std::string key(
        dotted.substr(start, dot == std::string_view::npos ? dotted.npos : dot - start));
    const YAML::Node& const_cur = cur;
    const bool in_list = cur.IsSequence() && is_index(key) && std::stoul(key) < cur.size();
    if (!in_list && !cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next = in_list ? const_cur[std::stoul(key)] : const_cur[key];
    if (!next) return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(next);
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return cur;
}

// " (sim.disturbances has 0 items; ...)" when `dotted` goes into a list past its end: an entry
// that is not there cannot be set key by key, only the whole list can.
std::string missing_item_hint(const YAML::Node& root, const std::string& dotted) {
  std::size_t start = 0;
  while (start < dotted.size()) {
    const std::size_t dot = dotted.find('.', start);
    if (dot == std::string::npos) break;
    const std::string prefix = dotted.substr(0, dot);
    const YAML::Node node = find(root, prefix);
    if (!node) break;
    const std::size_t next_dot = dotted.find('.', dot + 1);
    const std::string key = dotted.substr(
        dot + 1, next_dot == std::string::npos ? std::string::npos : next_dot - dot - 1);
    if (node.IsSequence() && is_index(key) && std::stoul(key) >= node.size()) {
      return " (" + prefix + " has " + std::to_string(node.size()) +
             (node.size() == 1 ? " item" : " items") + ": give the whole list, " + prefix +
             "=[{...}, ...])";
    }
    start = dot + 1;
  }
  return "";
}

std::string closest_key(const YAML::Node& map, std::string_view key) {
  std::string best;
  std::size_t best_d = 4;
  if (!map.IsMap()) return best;
  for (const auto& kv : map) {
    const auto k = kv.first.as<std::string>();
    const std::size_t d = edit_distance(k, key);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

}  // namespace

Config Config::load_file(const fs::path& path) {
  const YAML::Node raw = load_yaml_file(path);
  if (!raw.IsMap()) throw ConfigError(path.string() + ": top level must be a map");
  Config c;
  c.state_->root = resolve(raw, "", path.lexically_normal().string(), path.parent_path(),
                           c.state_->leaf_source, 0);
  return c;
}

Config Config::from_string(std::string_view yaml, std::string source_name,
                           const fs::path& base_dir) {
  const YAML::Node raw = parse_yaml(yaml, source_name);
  if (!raw.IsMap()) throw ConfigError(source_name + ": top level must be a map");
  Config c;
  c.state_->root = resolve(raw, "", source_name, base_dir, c.state_->leaf_source, 0);
  return c;
}

void Config::set(std::string_view dotted_path, std::string_view value, std::string source) {
  const std::string path(dotted_path);
  YAML::Node target = find(state_->root, path);
  if (!target || target.IsMap()) {
    // Name the deepest existing parent and suggest a near key to make typos obvious.
    const std::size_t dot = path.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : path.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? path : path.substr(dot + 1);
    std::string msg = source + ": " + path + ": ";
    msg += target ? "is a section, not a value" : "unknown key";
    if (!target) msg += missing_item_hint(state_->root, path);
    const YAML::Node parent_node = parent.empty() ? state_->root : find(state_->root, parent);
    const std::string near = closest_key(parent_node, leaf);
    if (!target && !near.empty()) msg += " (did you mean " + join(parent, near) + "?)";
    throw ConfigError(msg);
  }
  const YAML::Node parsed = parse_yaml(value, source + " " + path);
  if (parsed.IsMap()) throw ConfigError(source + ": " + path + ": value must be a scalar or list");
  // Assign through the parent so the tree (shared handles) sees the new node.
  const std::size_t dot = path.rfind('.');
  YAML::Node parent =
      dot == std::string::npos ? state_->root : find(state_->root, path.substr(0, dot));
  const std::string leaf = dot == std::string::npos ? path : path.substr(dot + 1);
  if (parent.IsSequence()) {
    parent[std::stoul(leaf)] = parsed;
  } else {
    parent[leaf] = parsed;
  }
  // Leaf by leaf, as a file's value would be: the entries of a list of sections are then read,
  // range-checked and checked for unknown keys like a file's, and their errors name `source`.
  erase_below(state_->leaf_source, path);
  record_leaves(parsed, path, source, state_->leaf_source);
}

void Config::add_default_section(std::string_view key, const fs::path& file) {
  if (has(key)) return;
  const YAML::Node raw = load_yaml_file(file);
  if (!raw.IsMap()) throw ConfigError(file.string() + ": top level must be a map");
  state_->root[std::string(key)] = resolve(raw, std::string(key), file.lexically_normal().string(),
                                           file.parent_path(), state_->leaf_source, 0);
}

Section Config::section(std::string_view dotted_path) const {
  YAML::Node node = dotted_path.empty() ? state_->root : find(state_->root, dotted_path);
  const std::string path(dotted_path);
  if (!node || !node.IsMap()) {
    throw ConfigError(source_of(path) + ": " + path + ": missing section");
  }
  return Section(state_, node, path);
}

bool Config::has(std::string_view dotted_path) const {
  return static_cast<bool>(find(state_->root, dotted_path));
}

void Config::check_all_used() const {
  for (const auto& [path, source] : state_->leaf_source) {
    if (state_->used.count(path)) continue;
    const std::size_t dot = path.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : path.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? path : path.substr(dot + 1);
    std::string msg = source + ": " + path + ": unknown key";
    // Suggest a key of the same map that was read, which is where a typo usually comes from.
    std::string best;
    std::size_t best_d = 4;
    for (const auto& used : state_->used) {
      const std::size_t udot = used.rfind('.');
      if ((udot == std::string::npos ? "" : used.substr(0, udot)) != parent) continue;
      const std::string cand = udot == std::string::npos ? used : used.substr(udot + 1);
      const std::size_t d = edit_distance(cand, leaf);
      if (d < best_d) {
        best_d = d;
        best = cand;
      }
    }
    if (!best.empty()) msg += " (did you mean " + join(parent, best) + "?)";
    throw ConfigError(msg);
  }
}

std::string Config::to_yaml() const {
  YAML::Emitter out;
  out.SetIndent(2);
  out.SetDoublePrecision(17);
  out << state_->root;
  return std::string(out.c_str()) + "\n";
}

std::string Config::source_of(std::string_view dotted_path) const {
  std::string p(dotted_path);
  while (true) {
    auto it = state_->leaf_source.find(p);
    if (it != state_->leaf_source.end()) return it->second;
    // A section: report the file of its first leaf.
    auto lb = state_->leaf_source.lower_bound(p.empty() ? p : p + ".");
    if (lb != state_->leaf_source.end() && (p.empty() || lb->first.rfind(p + ".", 0) == 0)) {
      return lb->second;
    }
    if (p.empty()) return "<config>";
    const std::size_t dot = p.rfind('.');
    p = dot == std::string::npos ? "" : p.substr(0, dot);
  }
}

// ----------------------------------------------------------------------------------------------

std::string Section::key_path(std::string_view key) const { return join(path_, key); }

bool Section::has(std::string_view key) const {
  const YAML::Node& n = node_;
  return static_cast<bool>(n[std::string(key)]);
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void Section::fail(std::string_view key, const std::string& what) const {
  Config c;
  c.state_ = state_;
  const std::string p = key_path(key);
  throw ConfigError(c.source_of(p) + ": " + p + ": " + what);
}

void Section::mark_used(std::string_view key) const { state_->used.insert(key_path(key)); }

std::string Section::take_yaml() const {
  const std::string prefix = path_.empty() ? "" : path_ + ".";
  for (auto it = state_->leaf_source.lower_bound(prefix); it != state_->leaf_source.end(); ++it) {
    if (it->first.compare(0, prefix.size(), prefix) != 0) break;
    state_->used.insert(it->first);
  }
  YAML::Emitter out;
  out.SetIndent(2);
  out.SetDoublePrecision(17);
  out << node_;
  return std::string(out.c_str()) + "\n";
}

std::string Section::source_of(std::string_view key) const {
  Config c;
  c.state_ = state_;
  return c.source_of(key_path(key));
}

YAML::Node Section::get(std::string_view key, const char* expected) const {
  const YAML::Node& n = node_;
  YAML::Node v = n[std::string(key)];
  if (!v) fail(key, std::string("missing (expected ") + expected + ")");
  mark_used(key);
  return v;
}

double Section::number(std::string_view key, double min, double max) const {
  const std::string range = "a number in [" + format_number(min) + ", " + format_number(max) + "]";
  const YAML::Node v = get(key, range.c_str());
  double x = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, x)) {
    fail(key, "must be " + range + ", got '" + (v.IsScalar() ? v.Scalar() : "a non-scalar") + "'");
  }
  if (!std::isfinite(x) || x < min || x > max) {
    fail(key, format_number(x) + " out of range, must be " + range);
  }
  return x;
}

std::optional<double> Section::number_or_auto(std::string_view key, double min, double max) const {
  const YAML::Node v = get(key, "a number or auto");
  if (v.IsScalar() && v.Scalar() == "auto") return std::nullopt;
  return number(key, min, max);
}

double Section::number_or(std::string_view key, double fallback, double min, double max) const {
  return has(key) ? number(key, min, max) : fallback;
}

int Section::integer(std::string_view key, int min, int max) const {
  const std::string range =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const YAML::Node v = get(key, range.c_str());
  long long x = 0;
  if (!v.IsScalar() || !YAML::convert<long long>::decode(v, x)) {
    fail(key, "must be " + range + ", got '" + (v.IsScalar() ? v.Scalar() : "a non-scalar") + "'");
  }
  if (x < min || x > max) fail(key, std::to_string(x) + " out of range, must be " + range);
  return static_cast<int>(x);
}

bool Section::boolean(std::string_view key) const {
  const YAML::Node v = get(key, "true or false");
  bool b = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) {
    fail(key, "must be true or false, got '" + (v.IsScalar() ? v.Scalar() : "a non-scalar") + "'");
  }
  return b;
}

std::string Section::string(std::string_view key) const {
  const YAML::Node v = get(key, "a string");
  if (!v.IsScalar()) fail(key, "must be a string");
  return v.Scalar();
}

std::string Section::choice(std::string_view key,
                            std::initializer_list<std::string_view> allowed) const {
  std::string list;
  for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
  const YAML::Node v = get(key, ("one of " + list).c_str());
  const std::string s = v.IsScalar() ? v.Scalar() : "";
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
    fail(key, "'" + s + "' is not allowed, must be one of: " + list);
  }
  return s;
}

std::vector<double> Section::numbers(std::string_view key, std::size_t count, double min,
                                     double max) const {
  const std::string what = "a list of " + std::to_string(count) + " numbers in [" +
                           format_number(min) + ", " + format_number(max) + "]";
  const YAML::Node v = get(key, what.c_str());
  if (!v.IsSequence() || v.size() != count) fail(key, "must be " + what);
  std::vector<double> out;
  for (const auto& e : v) {
    double x = 0.0;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, x) || !std::isfinite(x) || x < min ||
        x > max) {
      fail(key, "must be " + what + ", got element '" + (e.IsScalar() ? e.Scalar() : "?") + "'");
    }
    out.push_back(x);
  }
  return out;
}

std::vector<Section> Section::list(std::string_view key) const {
  const YAML::Node& n = node_;
  const YAML::Node v = n[std::string(key)];
  if (!v) fail(key, "missing (expected a list of sections)");
  if (!v.IsSequence()) fail(key, "must be a list of sections ([] for none)");
  std::vector<Section> out;
  if (v.size() == 0) mark_used(key);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string item = std::string(key) + "." + std::to_string(i);
    if (!v[i].IsMap()) fail(item, "must be a section (a map)");
    mark_used(item);  // an empty entry is a leaf of its own (record_leaves)
    out.push_back(Section(state_, v[i], key_path(item)));
  }
  return out;
}

std::vector<std::string> Section::strings(std::string_view key) const {
  const YAML::Node v = get(key, "a list of strings");
  if (!v.IsSequence()) fail(key, "must be a list of strings ([] for none)");
  std::vector<std::string> out;
  for (const auto& e : v) {
    if (!e.IsScalar()) fail(key, "must be a list of strings");
    out.push_back(e.Scalar());
  }
  return out;
}

Section Section::child(std::string_view key) const {
  const YAML::Node& n = node_;
  YAML::Node v = n[std::string(key)];
  if (!v) fail(key, "missing section");
  if (!v.IsMap()) fail(key, "must be a section (a map of keys)");
  return Section(state_, v, key_path(key));
}

std::vector<std::filesystem::path> config_dirs() {
  return {fs::path("config"), fs::path(STRIDE_CONFIG_DIR)};
}

std::filesystem::path find_config_file(const std::filesystem::path& relative) {
  const std::vector<fs::path> dirs = config_dirs();
  for (const fs::path& d : dirs) {
    if (fs::is_regular_file(d / relative)) return d / relative;
  }
  throw ConfigError((dirs[0] / relative).string() + ": not found (nor in " +
                    (dirs[1] / relative).string() + ")");
}

}  // namespace stride::config
