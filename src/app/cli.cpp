#include "app/cli.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>
#include <string_view>

namespace stride::app::cli {
namespace {

// "10", "0.01", "3600": a range bound as a person writes it.
std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// What an option's value may be, for its --help line and its error message.
std::string allowed_values(const OptionSpec& o) {
  const bool has_max = std::isfinite(o.max);
  switch (o.kind) {
    case ValueKind::kNumber:
    case ValueKind::kInteger: {
      const std::string what = o.kind == ValueKind::kNumber ? "a number" : "an integer";
      if (o.min_exclusive) return what + " > " + format_number(o.min);
      if (has_max) return what + " in [" + format_number(o.min) + ", " + format_number(o.max) + "]";
      return what + " >= " + format_number(o.min);
    }
    case ValueKind::kKeyValue:
      return "key=value";
    case ValueKind::kChoice: {
      std::string s;
      for (std::size_t i = 0; i < o.choices.size(); ++i) {
        s += (i == 0 ? "" : i + 1 == o.choices.size() ? " or " : ", ") + o.choices[i];
      }
      return s;
    }
    case ValueKind::kFlag:
    case ValueKind::kText:
      break;
  }
  return "";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// " (did you mean --duration?)" for a word a typo or two away from a known one, else "". Short
// words get one edit only: "--out" is not a misspelled "--bus".
std::string suggestion(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(1, word.size() / 4) + 1;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best.empty() ? "" : " (did you mean " + best + "?)";
}

// "a, b or c"
std::string word_list(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i) {
    s += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  }
  return s;
}

std::vector<std::string> subcommand_names(const CommandSpec& spec) {
  std::vector<std::string> names;
  for (const auto& s : spec.subcommands) names.push_back(s.name);
  return names;
}

const OptionSpec* find_option(const CommandSpec& spec, const std::string& name) {
  for (const auto& o : spec.options) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

// The option names a misspelling is compared with: the visible ones and --help.
std::vector<std::string> known_options(const CommandSpec& spec) {
  std::vector<std::string> names = {"--help"};
  for (const auto& o : spec.options) {
    if (!o.hidden) names.push_back(o.name);
  }
  return names;
}

// Declares `spec` on `app`: the same description parses the words and prints --help.
void declare(CLI::App& app, const CommandSpec& spec) {
  // Unknown words are collected, not thrown: this file reports them with a suggestion.
  app.allow_extras(true);
  if (!spec.notes.empty()) app.footer(spec.notes);
  for (const auto& p : spec.positionals) {
    CLI::Option* positional = app.add_option(p.name)->description(p.help)->type_name("");
    // For the help's usage line. Not with sub-commands: CLI11 would fill a required positional
    // before it looks for a sub-command (`stride hw check` would name a scenario "check").
    if (p.required && spec.subcommands.empty()) positional->required();
  }
  for (const auto& o : spec.options) {
    std::string help = o.help;
    if (o.kind == ValueKind::kNumber || o.kind == ValueKind::kInteger ||
        o.kind == ValueKind::kChoice) {
      help += (help.empty() ? "" : "; ") + allowed_values(o);
    }
    if (o.repeatable) help += " (repeatable)";
    CLI::Option* option = o.kind == ValueKind::kFlag
                              ? app.add_flag(o.name)->description(help)
                              : app.add_option(o.name)->description(help)->type_name(o.value_name);
    // Every occurrence is kept; ParsedCommand::value() lets the last one win, as it always has.
    option->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    if (o.hidden) option->group("");
  }
  for (const auto& sub : spec.subcommands) {
    CLI::App* child = app.add_subcommand(sub.name, sub.summary);
    declare(*child, sub);
  }
  // One sub-command at most: `stride node sim controller` names a scenario "controller" rather
  // than chaining two nodes.
  if (!spec.subcommands.empty()) app.require_subcommand(0, 1);
}

std::unique_ptr<CLI::App> make_app(const CommandSpec& spec, const std::string& path) {
  auto app = std::make_unique<CLI::App>(spec.summary, "stride " + path);
  // Before any sub-command is added: they share the parent's formatter.
  app->get_formatter()->label("Usage", "usage");
  app->get_formatter()->column_width(32);
  declare(*app, spec);
  return app;
}

// One level of the chosen command: the app, its spec and its words after `stride`.
struct Level {
  const CLI::App* app;
  const CommandSpec* spec;
  std::string path;
};

std::vector<Level> chosen_levels(const CLI::App& root, const CommandSpec& spec,
                                 const std::string& path) {
  std::vector<Level> levels = {{&root, &spec, path}};
  for (;;) {
    const Level& last = levels.back();
    const auto chosen = last.app->get_subcommands();
    if (chosen.empty()) break;
    const CLI::App* app = chosen.front();
    const auto& subs = last.spec->subcommands;
    const auto it = std::find_if(subs.begin(), subs.end(),
                                 [&](const CommandSpec& s) { return s.name == app->get_name(); });
    if (it == subs.end()) break;
    levels.push_back({app, &*it, last.path + " " + it->name});
  }
  return levels;
}

// The words CLI11 did not take at one level: unknown options, surplus arguments, a misspelled
// sub-command.
void check_extras(const Level& level, const Level& leaf) {
  bool positional_only = false;  // after "--" every word is an argument
  for (const std::string& word : level.app->remaining()) {
    if (word == "--" && !positional_only) {
      positional_only = true;
      continue;
    }
    const bool looks_like_option = !positional_only && word.size() > 1 && word[0] == '-';
    if (looks_like_option) {
      const std::string name = word.substr(0, word.find('='));
      if (level.app != leaf.app && find_option(*leaf.spec, name) != nullptr) {
        throw UsageError(leaf.path, name + ": give it after `" + leaf.spec->name + "`");
      }
      throw UsageError(leaf.path,
                       word + ": unknown option" + suggestion(name, known_options(*leaf.spec)));
    }
    if (!level.spec->subcommands.empty() && level.app == leaf.app &&
        level.spec->positionals.empty()) {
      const auto names = subcommand_names(*level.spec);
      throw UsageError(level.path, word + ": unknown sub-command, expected " + word_list(names) +
                                       suggestion(word, names));
    }
    throw UsageError(leaf.path, word + ": unexpected argument");
  }
}

// `value` checked against `o`; returns what the command sees ("" for a flag).
std::string checked_value(const OptionSpec& o, const std::string& value, const std::string& path) {
  const auto fail = [&] {
    return UsageError(path, o.name + " " + value + ": expected " + allowed_values(o));
  };
  switch (o.kind) {
    case ValueKind::kFlag:
      // CLI11 records a plain flag as "true" and also accepts --flag=value: a flag takes none.
      if (value != "true") throw UsageError(path, o.name + "=" + value + ": a flag takes no value");
      return "";
    case ValueKind::kText:
      return value;
    case ValueKind::kNumber:
    case ValueKind::kInteger: {
      double v = 0.0;
      const char* end = value.data() + value.size();
      const auto [ptr, ec] = std::from_chars(value.data(), end, v);
      const bool whole = o.kind == ValueKind::kNumber || v == std::floor(v);
      const bool above_min = o.min_exclusive ? v > o.min : v >= o.min;
      if (value.empty() || ec != std::errc() || ptr != end || !std::isfinite(v) || !whole ||
          !above_min || v > o.max) {
        throw fail();
      }
      return value;
    }
    case ValueKind::kKeyValue: {
      const auto eq = value.find('=');
      if (eq == std::string::npos || eq == 0) throw fail();
      return value;
    }
    case ValueKind::kChoice:
      if (std::find(o.choices.begin(), o.choices.end(), value) == o.choices.end()) throw fail();
      return value;
  }
  return value;
}

// The options and positionals of one level, in command-line order.
void collect(const Level& level, const Level& leaf, ParsedCommand& parsed) {
  std::map<const CLI::Option*, std::size_t> used;  // results taken so far, per option
  for (const CLI::Option* option : level.app->parse_order()) {
    const std::size_t index = used[option]++;
    if (index >= option->results().size()) continue;
    const std::string& value = option->results()[index];
    if (option->get_positional()) {
      if (level.app != leaf.app) throw UsageError(leaf.path, value + ": unexpected argument");
      parsed.positionals[option->get_name(true)] = value;
      continue;
    }
    // Every option here has a long name; get_name() is "" for the hidden ones.
    const std::string name = "--" + option->get_lnames().front();
    const OptionSpec* spec = find_option(*leaf.spec, name);
    // An option of the parent before the sub-command: kept where the sub-command has it too.
    if (spec == nullptr) {
      throw UsageError(leaf.path, name + ": not an option of stride " + leaf.path);
    }
    parsed.occurrences.push_back({name, checked_value(*spec, value, leaf.path)});
  }
}

}  // namespace

UsageError::UsageError(std::string command, const std::string& message)
    : std::runtime_error(message), command_(std::move(command)) {}

namespace {
OptionSpec option(std::string name, std::string value_name, std::string help, ValueKind kind) {
  OptionSpec o;
  o.name = std::move(name);
  o.value_name = std::move(value_name);
  o.help = std::move(help);
  o.kind = kind;
  return o;
}
}  // namespace

OptionSpec flag(std::string name, std::string help) {
  return option(std::move(name), "", std::move(help), ValueKind::kFlag);
}

OptionSpec text(std::string name, std::string value_name, std::string help) {
  return option(std::move(name), std::move(value_name), std::move(help), ValueKind::kText);
}

OptionSpec number(std::string name, std::string value_name, std::string help, double min,
                  double max) {
  OptionSpec o =
      option(std::move(name), std::move(value_name), std::move(help), ValueKind::kNumber);
  o.min = min;
  o.max = max;
  return o;
}

OptionSpec number_above(std::string name, std::string value_name, std::string help, double min) {
  OptionSpec o = number(std::move(name), std::move(value_name), std::move(help), min);
  o.min_exclusive = true;
  return o;
}

OptionSpec integer(std::string name, std::string value_name, std::string help, double min,
                   double max) {
  OptionSpec o = number(std::move(name), std::move(value_name), std::move(help), min, max);
  o.kind = ValueKind::kInteger;
  return o;
}

OptionSpec key_value(std::string name, std::string help) {
  OptionSpec o = option(std::move(name), "key=value", std::move(help), ValueKind::kKeyValue);
  o.repeatable = true;
  return o;
}

OptionSpec choice(std::string name, std::string value_name, std::string help,
                  std::vector<std::string> choices) {
  OptionSpec o =
      option(std::move(name), std::move(value_name), std::move(help), ValueKind::kChoice);
  o.choices = std::move(choices);
  return o;
}

OptionSpec hidden(OptionSpec option) {
  option.hidden = true;
  return option;
}

OptionSpec repeatable(OptionSpec option) {
  option.repeatable = true;
  return option;
}

bool ParsedCommand::has(const std::string& option) const {
  return std::any_of(occurrences.begin(), occurrences.end(),
                     [&](const Occurrence& o) { return o.option == option; });
}

std::string ParsedCommand::value(const std::string& option, const std::string& fallback) const {
  for (auto it = occurrences.rbegin(); it != occurrences.rend(); ++it) {
    if (it->option == option) return it->value;
  }
  return fallback;
}

std::vector<std::string> ParsedCommand::values(const std::string& option) const {
  std::vector<std::string> out;
  for (const auto& o : occurrences) {
    if (o.option == option) out.push_back(o.value);
  }
  return out;
}

double ParsedCommand::number(const std::string& option, double fallback) const {
  if (!has(option)) return fallback;
  const std::string v = value(option);
  double d = fallback;
  std::from_chars(v.data(), v.data() + v.size(), d);  // checked by parse()
  return d;
}

std::string ParsedCommand::positional(const std::string& name) const {
  const auto it = positionals.find(name);
  return it == positionals.end() ? "" : it->second;
}

ParsedCommand parse(const CommandSpec& spec, const std::string& path,
                    const std::vector<std::string>& args) {
  const auto app = make_app(spec, path);
  try {
    // CLI11 takes the words last-first.
    app->parse(std::vector<std::string>(args.rbegin(), args.rend()));
  } catch (const CLI::CallForHelp&) {
    throw HelpRequested(app->help());  // the chosen sub-command's, if one was given
  } catch (const CLI::RequiredError&) {
    // A missing positional: the words are all parsed; the checks below name it.
  } catch (const CLI::CallForAllHelp&) {
    throw HelpRequested(app->help("", CLI::AppFormatMode::All));
  } catch (const CLI::ArgumentMismatch& e) {
    // The words ran out after an option that needs a value (CLI11 takes the next word
    // otherwise, even one starting with '-': --duration -1).
    const Level leaf = chosen_levels(*app, spec, path).back();
    const std::string word = args.empty() ? "" : args.back();
    const OptionSpec* o = find_option(*leaf.spec, word.substr(0, word.find('=')));
    if (o == nullptr) throw UsageError(leaf.path, e.what());
    throw UsageError(leaf.path, o->name + ": needs a value (" + o->value_name + ")");
  } catch (const CLI::ParseError& e) {
    throw UsageError(chosen_levels(*app, spec, path).back().path, e.what());
  }
  const std::vector<Level> levels = chosen_levels(*app, spec, path);
  const Level& leaf = levels.back();
  for (const Level& level : levels) check_extras(level, leaf);
  ParsedCommand parsed;
  parsed.path = leaf.path;
  if (levels.size() > 1) parsed.subcommand = leaf.spec->name;
  for (const Level& level : levels) collect(level, leaf, parsed);
  for (const auto& p : leaf.spec->positionals) {
    if (!p.required || parsed.positionals.count(p.name) != 0) continue;
    std::string message = "missing <" + p.name + ">";
    if (!leaf.spec->subcommands.empty()) {
      message += " or a sub-command (" + word_list(subcommand_names(*leaf.spec)) + ")";
    }
    throw UsageError(leaf.path, message);
  }
  if (leaf.spec->needs_subcommand) {
    throw UsageError(leaf.path, "missing sub-command: " + word_list(subcommand_names(*leaf.spec)));
  }
  return parsed;
}

std::string help_text(const CommandSpec& spec, const std::string& path,
                      const std::vector<std::string>& subcommand_words) {
  std::vector<std::string> words = subcommand_words;
  words.push_back("--help");
  try {
    parse(spec, path, words);
  } catch (const HelpRequested& help) {
    return help.text();
  }
  return make_app(spec, path)->help();  // not reached: --help always asks for help
}

std::pair<std::string, std::string> split_key_value(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) return {text, ""};
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::string version_line() { return std::string("stride ") + STRIDE_VERSION; }

namespace {

// "node sim <scenario>" for the command list.
std::string synopsis(const CommandSpec& spec, const std::string& path) {
  std::string s = path;
  for (const auto& p : spec.positionals) {
    s += p.required ? " <" + p.name + ">" : " [<" + p.name + ">]";
  }
  return s;
}

// One line per runnable command: a command with sub-commands lists them, and itself too if
// it runs without one (stride hw <scenario>, stride bench).
void list_lines(const CommandSpec& spec, const std::string& path,
                std::vector<std::pair<std::string, std::string>>& lines,
                std::set<std::string>& listed) {
  if (!spec.needs_subcommand && listed.insert(path).second) {
    lines.emplace_back(synopsis(spec, path), spec.summary);
  }
  for (const auto& sub : spec.subcommands) list_lines(sub, path + " " + sub.name, lines, listed);
}

// The command whose path is the longest run of leading words, and how many words it took.
std::pair<const Command*, std::size_t> find_command(const std::vector<Command>& commands,
                                                    const std::vector<std::string>& words) {
  const Command* best = nullptr;
  std::size_t best_words = 0;
  for (const auto& c : commands) {
    std::istringstream in(c.path);
    std::size_t n = 0;
    bool match = true;
    for (std::string w; in >> w; ++n) {
      if (n >= words.size() || words[n] != w) {
        match = false;
        break;
      }
    }
    if (match && n > best_words) {
      best = &c;
      best_words = n;
    }
  }
  return {best, best_words};
}

}  // namespace

std::string command_list(const std::vector<Command>& commands) {
  std::vector<std::pair<std::string, std::string>> lines;
  std::set<std::string> listed;
  for (const auto& c : commands) list_lines(c.spec, c.path, lines, listed);
  lines.emplace_back("help [<command>]", "this list, or a command's options (same as --help)");
  lines.emplace_back("--version", "print the version");
  std::size_t width = 0;
  for (const auto& [synopsis_text, summary] : lines) width = std::max(width, synopsis_text.size());
  std::string s =
      "usage: stride <command> [options]   (stride <command> --help: its options)\n\ncommands:\n";
  for (const auto& [synopsis_text, summary] : lines) {
    s += "  " + synopsis_text + std::string(width + 2 - synopsis_text.size(), ' ') + summary + "\n";
  }
  s += "\nexit codes: 0 ok, 1 the robot fell, 2 bad input (config, arguments, files),\n"
       "            3 a DDS peer went silent (motors to damping), 130 stride sweep interrupted\n";
  return s;
}

int run_stride(const std::vector<Command>& commands, const std::vector<std::string>& words,
               std::ostream& out, std::ostream& err) {
  if (words.empty()) {
    err << command_list(commands);
    return 2;
  }
  const std::string& first = words.front();
  if (first == "--help" || first == "-h" || (first == "help" && words.size() == 1)) {
    out << command_list(commands);
    return 0;
  }
  if (first == "--version") {
    out << version_line() << "\n";
    return 0;
  }
  const bool help = first == "help";
  const std::vector<std::string> command_words(words.begin() + (help ? 1 : 0), words.end());
  const auto [command, used] = find_command(commands, command_words);
  if (command == nullptr) {
    std::vector<std::string> names = {"help", "--version"};
    for (const auto& c : commands) names.push_back(c.path.substr(0, c.path.find(' ')));
    err << "stride: " << command_words.front() << ": unknown command"
        << suggestion(command_words.front(), names) << " (see: stride help)\n";
    return 2;
  }
  const std::vector<std::string> rest(command_words.begin() + static_cast<long>(used),
                                      command_words.end());
  try {
    if (help) {
      out << help_text(command->spec, command->path, rest);
      return 0;
    }
    return command->run(rest);
  } catch (const HelpRequested& h) {
    out << h.text();
    return 0;
  } catch (const UsageError& e) {
    err << "stride " << e.command() << ": " << e.what() << " (see: stride " << e.command()
        << " --help)\n";
    return 2;
  }
}

}  // namespace stride::app::cli
