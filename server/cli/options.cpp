#include "server/cli/options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "engine/common/errors.hpp"
#include "server/cli/output_file.hpp"

namespace nnm::cli {

std::optional<std::string> Options::optional_value(const std::string& name) const {
  const auto found = values_.find(name);
  if (found == values_.end()) return std::nullopt;
  return found->second;
}

// A decimal number with an optional sign, as JSON writes them (no hex, no surrounding spaces), finite.
double Options::number(const std::string& name) const {
  const std::string& text = value(name);
  const char* first = text.data() + (text.starts_with('+') && text.size() > 1 && text[1] != '-' ? 1 : 0);
  const char* last = text.data() + text.size();
  double x = 0.0;
  const auto [end, error] = std::from_chars(first, last, x, std::chars_format::general);
  if (error != std::errc() || end != last || !std::isfinite(x))
    throw InputError("--" + name, "'" + text + "' is not a finite number");
  return x;
}

std::vector<double> Options::numbers(const std::string& name, char separator) const {
  const std::string& text = value(name);
  std::vector<double> out;
  for (std::size_t begin = 0;;) {
    const std::size_t end = std::min(text.find(separator, begin), text.size());
    Options single;
    single.values_[name] = text.substr(begin, end - begin);
    if (single.values_[name].empty())
      throw InputError("--" + name, "item " + std::to_string(out.size() + 1) + " of '" + text +
                                        "' is empty (numbers separated by '" + separator + "')");
    out.push_back(single.number(name));
    if (end == text.size()) return out;
    begin = end + 1;
  }
}

std::optional<Options> parse_options(const CommandSpec& spec, const std::vector<std::string>& args, std::string& help_out) {
  Options options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      help_out = help_text(spec);
      return std::nullopt;
    }
    if (arg.rfind("--", 0) != 0) throw InputError(arg, "unexpected argument (options start with --)");
    std::string name = arg.substr(2), value;
    const std::size_t equals = name.find('=');
    const bool inline_value = equals != std::string::npos;
    if (inline_value) {
      value = name.substr(equals + 1);
      name = name.substr(0, equals);
    }
    const OptionSpec* option = nullptr;
    for (const OptionSpec& candidate : spec.options)
      if (candidate.name == name) option = &candidate;
    if (!option) throw InputError("--" + name, "unknown option for 'nnm " + spec.name + "' (see nnm " + spec.name + " --help)");
    if (options.has(name)) throw InputError("--" + name, "given twice");
    if (!option->value_name.empty() && !inline_value) {
      if (i + 1 >= args.size()) throw InputError("--" + name, "needs a value " + option->value_name);
      value = args[++i];
    }
    options.values_[name] = value;
  }
  for (const OptionSpec& option : spec.options)
    if (option.required && !options.has(option.name)) throw InputError("--" + option.name, "is required");
  for (const OptionSpec& option : spec.options)
    if (option.writes != Writes::nothing && options.has(option.name))
      check_writable("--" + option.name, options.value(option.name), option.writes == Writes::directory);
  return options;
}

std::string help_text(const CommandSpec& spec) {
  std::ostringstream out;
  out << "usage: nnm " << spec.name << " [options]\n" << spec.summary << "\n\noptions:\n";
  for (const OptionSpec& option : spec.options) {
    std::string left = "  --" + option.name + (option.value_name.empty() ? "" : " " + option.value_name);
    if (left.size() < 30) left.resize(30, ' ');
    out << left << " " << option.help << (option.required ? " (required)" : "") << "\n";
  }
  out << "  --help                       this text\n";
  return out.str();
}

}  // namespace nnm::cli
