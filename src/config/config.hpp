// A resolved, validated configuration tree.
//
// Config files are YAML. A map of the form `{include: path, key: override, ...}` is replaced by the
// YAML file at `path` (relative to the including file) with the other keys deep-merged on top.
// Every leaf remembers the file (or "--set") it came from, so that an error can name file, key and
// the allowed range. Modules read their parameters through Section's typed getters, which check
// ranges; Config::check_all_used() then rejects any leaf nobody read (a misspelled key).
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace stride::config {

/// A file of the shipped configuration tree, by its path under config/ ("hw/default.yaml"):
/// the working directory's config/ first (a user's edited copy), then the source tree's. Throws
/// ConfigError naming both places when neither has it.
std::filesystem::path find_config_file(const std::filesystem::path& relative);
/// The folders find_config_file() searches, in order.
std::vector<std::filesystem::path> config_dirs();

/// A bad configuration: the message is one line naming file, key and what is allowed.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Section;

/// The whole resolved tree of one run (what `config.yaml` in a run folder shows).
class Config {
 public:
  /// Loads a YAML file and resolves its includes. Throws ConfigError (missing file, bad YAML).
  static Config load_file(const std::filesystem::path& path);
  /// Parses YAML text; `source_name` is used in error messages and for relative includes' base.
  static Config from_string(std::string_view yaml, std::string source_name,
                            const std::filesystem::path& base_dir = ".");

  /// Replaces the scalar or sequence at a dotted path (e.g. "controller.hlip.z0_m") by `value`
  /// (parsed as YAML). A list replaces the list whole, and a list of sections
  /// (`sim.disturbances=[{propeller: horizontal, ...}]`) is then read like one in a file: every
  /// entry's keys range-checked and checked for typos, errors naming `source`. Single entries stay
  /// addressable (`sim.disturbances.0.magnitude_N`). Throws ConfigError naming the path if it
  /// does not exist in the tree (and, for an entry past a list's end, how many it has).
  void set(std::string_view dotted_path, std::string_view value, std::string source = "--set");

  /// Adds the top-level section `key` from `file` (includes resolved, sources recorded) if the
  /// tree has none: a default every scenario shares (the world) without each file naming it.
  void add_default_section(std::string_view key, const std::filesystem::path& file);

  /// A typed, range-checked view of the map at a dotted path ("" = root).
  Section section(std::string_view dotted_path) const;
  bool has(std::string_view dotted_path) const;

  /// Throws ConfigError for the first leaf no Section getter has read (typo or obsolete key).
  void check_all_used() const;

  /// The resolved tree as YAML: a standalone file that reproduces this configuration.
  std::string to_yaml() const;
  /// The file a leaf (or the nearest enclosing node) came from.
  std::string source_of(std::string_view dotted_path) const;

 private:
  friend class Section;
  struct State {
    YAML::Node root;
    std::map<std::string, std::string> leaf_source;  // dotted leaf path -> file or "--set"
    std::set<std::string> used;
  };
  std::shared_ptr<State> state_ = std::make_shared<State>();
};

/// A view onto one map of the tree. Getters throw ConfigError on a missing key, wrong type or
/// out-of-range value, with file, dotted key and allowed range in the message.
class Section {
 public:
  const std::string& path() const { return path_; }
  std::string key_path(std::string_view key) const;
  bool has(std::string_view key) const;
  /// Keys of this map, in file order.
  std::vector<std::string> keys() const;

  double number(std::string_view key, double min, double max) const;
  /// A number in [min, max], or the word `auto` (nullopt): a value the caller derives itself.
  std::optional<double> number_or_auto(std::string_view key, double min, double max) const;
  /// Like number(), but returns `fallback` when the key is absent.
  double number_or(std::string_view key, double fallback, double min, double max) const;
  int integer(std::string_view key, int min, int max) const;
  bool boolean(std::string_view key) const;
  std::string string(std::string_view key) const;
  /// A string that must be one of `allowed`.
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed) const;
  /// A sequence of exactly `count` numbers, each in [min, max].
  std::vector<double> numbers(std::string_view key, std::size_t count, double min,
                              double max) const;
  Section child(std::string_view key) const;
  /// The sections of a list of maps (e.g. `disturbances: [{type: step, ...}, ...]`); their keys
  /// are addressed as key.0.name, key.1.name, ... in --set and error messages.
  std::vector<Section> list(std::string_view key) const;
  /// A list of strings (may be empty).
  std::vector<std::string> strings(std::string_view key) const;
  /// This map as YAML, every leaf under it counted as read: for a section a reader outside C++
  /// validates itself (a Python controller's own keys).
  std::string take_yaml() const;
  /// The file a key of this map came from (or the nearest enclosing node's).
  std::string source_of(std::string_view key) const;
  /// Throws ConfigError "file: section.key: what" (for checks that span several keys).
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;

 private:
  friend class Config;
  Section(std::shared_ptr<Config::State> state, YAML::Node node, std::string path)
      : state_(std::move(state)), node_(std::move(node)), path_(std::move(path)) {}
  YAML::Node get(std::string_view key, const char* expected) const;
  void mark_used(std::string_view key) const;

  std::shared_ptr<Config::State> state_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace stride::config
