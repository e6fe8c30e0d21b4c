#pragma once
// A small strict command-line parser: every option declared with its meaning and unit, so --help writes itself.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace nnm::cli {

// What an option's value names that the command will write: checked when the options are parsed, so that a path that
// cannot be written is refused before the computation, not after it.
enum class Writes { nothing, file, directory };

struct OptionSpec {
  std::string name;        // without the leading "--"
  std::string value_name;  // empty for a flag
  std::string help;        // meaning and unit
  bool required = false;
  Writes writes = Writes::nothing;
};

struct CommandSpec {
  std::string name;
  std::string summary;
  std::vector<OptionSpec> options;
};

// Parsed options of one subcommand.
class Options {
 public:
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  // The value of an option that was given (callers check has() or declare it required).
  const std::string& value(const std::string& name) const { return values_.at(name); }
  std::optional<std::string> optional_value(const std::string& name) const;
  // The value as a finite number; InputError("--name") otherwise.
  double number(const std::string& name) const;
  // A list of finite numbers separated by `separator`, none empty; InputError("--name") otherwise.
  std::vector<double> numbers(const std::string& name, char separator = ',') const;
  std::map<std::string, std::string> values_;
};

// Parses args (after the subcommand); throws InputError("--x") for unknown, repeated, valueless or missing options, and
// for an output path that cannot be written.
// Returns nullopt when --help was asked for (the help text is then in help_out).
std::optional<Options> parse_options(const CommandSpec& spec, const std::vector<std::string>& args, std::string& help_out);

// The --help text of a subcommand.
std::string help_text(const CommandSpec& spec);

}  // namespace nnm::cli
