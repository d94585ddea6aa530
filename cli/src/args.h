#pragma once
// A small command-line parser shared by every `basso` subcommand: `--name value`, `--name=value`,
// boolean `--flag`s, short aliases (`-o`) and positionals. Unknown options and missing values are
// errors, never ignored. `--help` / `-h` are built in (see parse_or_help).

#include <expected>
#include <iosfwd>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "basso/base/error.h"

namespace basso::cli {

struct ParsedArgs {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;  // options that took a value, without the "--"
  std::set<std::string> flags;                // boolean flags given, without the "--"

  bool has(const std::string& name) const { return values.count(name) || flags.count(name); }
  std::optional<std::string> get(const std::string& name) const;
  // The value of an option known to be given (has() said so, or the parser requires it);
  // asking for an absent one is a bug in the command and throws std::out_of_range.
  const std::string& value(const std::string& name) const { return values.at(name); }
  // A finite number (or `fallback` when absent); the error names the option.
  Result<double> number(const std::string& name, double fallback) const;
  Result<int> integer(const std::string& name, int fallback) const;
};

// What parse_or_help gives back: the parsed arguments, or the exit status the command should
// return at once (0 after printing --help; exit_status(code) after printing a parse error).
using ParsedOrExit = std::expected<ParsedArgs, int>;

class ArgParser {
 public:
  // usage: "basso relief INPUT [options]"; description: one paragraph shown by --help.
  ArgParser(std::string usage, std::string description);
  ArgParser& option(std::string name, std::string value_name, std::string help);
  ArgParser& flag(std::string name, std::string help);
  // min/max positionals accepted (max -1 = any).
  ArgParser& positionals(int min, int max);
  // A short spelling of an option or flag: alias("-o", "output") makes `-o X` mean `--output X`.
  ArgParser& alias(std::string short_form, std::string name);

  Result<ParsedArgs> parse(std::span<const std::string> args) const;
  std::string help() const;
  // True when `--help` or `-h` stands where an option may stand (not as another option's value).
  bool asks_help(std::span<const std::string> args) const;

  // The preamble of every command: on --help/-h prints help() to `out` and returns 0; on a parse
  // error prints "basso <command>: error: ..." to `err` and returns its exit status; otherwise the
  // parsed arguments. Use: `auto a = parser.parse_or_help(args, "relief"); if (!a) return
  // a.error();`
  ParsedOrExit parse_or_help(std::span<const std::string> args, std::string_view command) const;
  ParsedOrExit parse_or_help(std::span<const std::string> args, std::string_view command,
                             std::ostream& out, std::ostream& err) const;

 private:
  struct Spec {
    std::string name, value_name, help;
    bool takes_value = false;
  };
  const Spec* find(std::string_view name) const;
  // The long name ("--output") a token stands for: itself unless it is an alias.
  std::string expand(const std::string& token) const;

  std::string usage_, description_;
  std::vector<Spec> specs_;
  std::map<std::string, std::string, std::less<>> aliases_;  // "-o" -> "output"
  int min_positional_ = 0, max_positional_ = -1;
};

// An invalid_argument error about option `--<option>` (Error::field "--<option>").
std::unexpected<Error> bad_option(const std::string& option, const std::string& message);

// Prints "basso <command>: wrote" and one line per written file: its path, then what it is.
void print_written(std::string_view command,
                   const std::vector<std::pair<std::string, std::string>>& written);

// Prints "basso <command>: error: <error>" to stderr and returns the exit status for it.
int report_error(std::string_view command, const Error& error);
int report_error(std::string_view command, const Error& error, std::ostream& err);

}  // namespace basso::cli
