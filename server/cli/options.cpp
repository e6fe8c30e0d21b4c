#include "server/cli/options.hpp"

#include <cmath>
#include <sstream>

#include "engine/common/errors.hpp"

namespace nnm::cli {

std::optional<std::string> Options::optional_value(const std::string& name) const {
  const auto found = values_.find(name);
  if (found == values_.end()) return std::nullopt;
  return found->second;
}

double Options::number(const std::string& name) const {
  const std::string& text = value(name);
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(x))
    throw InputError("--" + name, "'" + text + "' is not a finite number");
  return x;
}

std::vector<double> Options::numbers(const std::string& name) const {
  std::vector<double> out;
  std::stringstream stream(value(name));
  std::string item;
  while (std::getline(stream, item, ',')) {
    Options single;
    single.values_[name] = item;
    out.push_back(single.number(name));
  }
  if (out.empty()) throw InputError("--" + name, "needs a comma-separated list of numbers");
  return out;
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
