// stride's one command-line parser, on CLI11. Each command is described as data (CommandSpec:
// its positionals, options with their value checks, sub-commands); a CLI::App built from that
// description parses the arguments and prints `--help`, and `stride help` lists the commands
// from the same descriptions. Every bad command line becomes one UsageError.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace stride::app::cli {

/// A bad command line. The message is one line naming the option (or argument) and what is
/// allowed; `command` is the command it belongs to ("sim", "node sim") for the
/// "stride <command>: " prefix and the "(see: stride <command> --help)" hint.
class UsageError : public std::runtime_error {
 public:
  UsageError(std::string command, const std::string& message);
  const std::string& command() const { return command_; }

 private:
  std::string command_;
};

/// `--help` or `-h` was given: the command's help, for stdout (exit code 0). An exception
/// because it ends the command from inside its parse function, as CLI11's own CallForHelp does.
class HelpRequested : public std::exception {
 public:
  explicit HelpRequested(std::string text) : text_(std::move(text)) {}
  const std::string& text() const { return text_; }
  const char* what() const noexcept override { return "help requested"; }

 private:
  std::string text_;
};

/// How an option's value is checked before a command sees it.
enum class ValueKind {
  kFlag,      ///< no value
  kText,      ///< any text
  kNumber,    ///< a finite number in [min, max] ((min, max] with min_exclusive)
  kInteger,   ///< a whole number in [min, max]
  kKeyValue,  ///< key=value with a non-empty key
  kChoice,    ///< one of `choices`
};

struct OptionSpec {
  std::string name;        ///< "--duration"
  std::string value_name;  ///< shown after the name in the help ("S"); empty for a flag
  std::string help;
  ValueKind kind = ValueKind::kText;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::vector<std::string> choices;
  bool repeatable = false;  ///< every occurrence counts (--set); otherwise the last one wins
  bool hidden = false;      ///< internal (an option a command passes to its own child process)
};

/// A flag: `--no-log`.
OptionSpec flag(std::string name, std::string help);
/// An option with a text value: `--out DIR`.
OptionSpec text(std::string name, std::string value_name, std::string help);
/// A number in [min, max]: `--seconds S`.
OptionSpec number(std::string name, std::string value_name, std::string help, double min,
                  double max = std::numeric_limits<double>::infinity());
/// A number greater than `min`.
OptionSpec number_above(std::string name, std::string value_name, std::string help, double min);
/// A whole number in [min, max].
OptionSpec integer(std::string name, std::string value_name, std::string help, double min,
                   double max = std::numeric_limits<double>::infinity());
/// A repeatable key=value option: `--set key=value`.
OptionSpec key_value(std::string name, std::string help);
/// One of a fixed set of words.
OptionSpec choice(std::string name, std::string value_name, std::string help,
                  std::vector<std::string> choices);
/// The same option, parsed but not shown in --help.
OptionSpec hidden(OptionSpec option);
/// The same option, repeatable (each occurrence kept, in order).
OptionSpec repeatable(OptionSpec option);

struct PositionalSpec {
  std::string name;  ///< shown as <name>
  std::string help;
  bool required = true;
};

struct CommandSpec {
  std::string name;     ///< the command's own word: "sim", or "dds" in `stride bench dds`
  std::string summary;  ///< one line, for the command list and the top of --help
  std::vector<PositionalSpec> positionals;
  std::vector<OptionSpec> options;
  std::vector<CommandSpec> subcommands;
  bool needs_subcommand = false;  ///< `stride node` alone is not a command
  std::string notes;              ///< printed at the end of --help
};

/// One option as it appeared on the command line.
struct Occurrence {
  std::string option;  ///< the option's name as declared ("--set")
  std::string value;   ///< "" for a flag
};

/// A checked command line: every value passed its OptionSpec's check.
struct ParsedCommand {
  std::string path;                                ///< the command words after `stride`: "node sim"
  std::string subcommand;                          ///< the chosen sub-command ("sim"), "" if none
  std::vector<Occurrence> occurrences;             ///< options in command-line order
  std::map<std::string, std::string> positionals;  ///< by PositionalSpec::name, given ones only

  bool has(const std::string& option) const;
  /// The last occurrence's value (options that are not repeatable: the last one wins).
  std::string value(const std::string& option, const std::string& fallback = "") const;
  std::vector<std::string> values(const std::string& option) const;
  double number(const std::string& option, double fallback) const;
  std::string positional(const std::string& name) const;  ///< "" if not given
};

/// Parses `args` (the words after the command path) against `spec`. `path` is the command's
/// words after `stride` ("sim", "bench dds"), for messages and help. Throws UsageError, or
/// HelpRequested for --help / -h.
ParsedCommand parse(const CommandSpec& spec, const std::string& path,
                    const std::vector<std::string>& args);

/// The --help text of `path` (or of its sub-command named by `subcommand_words`).
std::string help_text(const CommandSpec& spec, const std::string& path,
                      const std::vector<std::string>& subcommand_words = {});

/// "key=value" (checked by the parser as kKeyValue) split at the first '='.
std::pair<std::string, std::string> split_key_value(const std::string& text);

/// "stride 0.1.0": the CMake project version.
std::string version_line();

/// A command of the `stride` tool: its description and what runs it.
struct Command {
  std::string path;  ///< "sim", "bench dds": the words that select it
  CommandSpec spec;
  std::function<int(const std::vector<std::string>&)> run;
};

/// The command list (`stride help`), generated from the specs.
std::string command_list(const std::vector<Command>& commands);

/// The `stride` tool: `words` are argv[1..]. Dispatches to the command whose path matches the
/// most leading words; `help [command]`, `--help`, `-h` and `--version` are answered here, and so
/// are the UsageError ("stride <command>: <message> (see: stride <command> --help)", exit code 2)
/// and HelpRequested (exit code 0) a command's parse function throws.
int run_stride(const std::vector<Command>& commands, const std::vector<std::string>& words,
               std::ostream& out, std::ostream& err);

}  // namespace stride::app::cli
