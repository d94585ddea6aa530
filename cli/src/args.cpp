#include "args.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>

namespace basso::cli {

std::optional<std::string> ParsedArgs::get(const std::string& name) const {
  auto it = values.find(name);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

Result<double> ParsedArgs::number(const std::string& name, double fallback) const {
  auto v = get(name);
  if (!v) return fallback;
  double out = 0;
  const char* end = v->data() + v->size();
  auto [ptr, ec] = std::from_chars(v->data(), end, out);
  if (ec != std::errc{} || ptr != end || !std::isfinite(out)) {
    Error e{ErrorCode::invalid_argument, "'" + *v + "' is not a finite number"};
    e.field = "--" + name;
    return std::unexpected(e);
  }
  return out;
}

Result<int> ParsedArgs::integer(const std::string& name, int fallback) const {
  auto v = get(name);
  if (!v) return fallback;
  int out = 0;
  const char* end = v->data() + v->size();
  auto [ptr, ec] = std::from_chars(v->data(), end, out);
  if (ec != std::errc{} || ptr != end) {
    Error e{ErrorCode::invalid_argument, "'" + *v + "' is not an integer"};
    e.field = "--" + name;
    return std::unexpected(e);
  }
  return out;
}

ArgParser::ArgParser(std::string usage, std::string description)
    : usage_(std::move(usage)), description_(std::move(description)) {}

ArgParser& ArgParser::option(std::string name, std::string value_name, std::string help) {
  specs_.push_back({std::move(name), std::move(value_name), std::move(help), true});
  return *this;
}

ArgParser& ArgParser::flag(std::string name, std::string help) {
  specs_.push_back({std::move(name), {}, std::move(help), false});
  return *this;
}

ArgParser& ArgParser::positionals(int min, int max) {
  min_positional_ = min;
  max_positional_ = max;
  return *this;
}

ArgParser& ArgParser::alias(std::string short_form, std::string name) {
  aliases_[std::move(short_form)] = "--" + std::move(name);
  return *this;
}

const ArgParser::Spec* ArgParser::find(std::string_view name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

std::string ArgParser::expand(const std::string& token) const {
  auto it = aliases_.find(token);
  return it == aliases_.end() ? token : it->second;
}

Result<ParsedArgs> ArgParser::parse(std::span<const std::string> args) const {
  ParsedArgs out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string a = expand(args[i]);
    if (a.size() < 3 || !a.starts_with("--")) {
      out.positional.push_back(a);
      continue;
    }
    std::string name = a.substr(2);
    std::optional<std::string> inline_value;
    if (auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name.resize(eq);
    }
    const Spec* spec = find(name);
    if (!spec)
      return fail(ErrorCode::invalid_argument, "unknown option --" + name + " (see --help)");
    if (!spec->takes_value) {
      if (inline_value) return fail(ErrorCode::invalid_argument, "--" + name + " takes no value");
      out.flags.insert(name);
    } else if (inline_value) {
      out.values[name] = *inline_value;
    } else if (i + 1 < args.size()) {
      out.values[name] = args[++i];
    } else {
      return fail(ErrorCode::invalid_argument,
                  "--" + name + " needs a value <" + spec->value_name + ">");
    }
  }
  const int n = static_cast<int>(out.positional.size());
  if (n < min_positional_ || (max_positional_ >= 0 && n > max_positional_))
    return fail(ErrorCode::invalid_argument, "usage: " + usage_);
  return out;
}

std::string ArgParser::help() const {
  std::string out = "usage: " + usage_ + "\n\n" + description_ + "\n\noptions:\n";
  for (const auto& s : specs_) {
    std::string left = "  --" + s.name + (s.takes_value ? " <" + s.value_name + ">" : "");
    if (left.size() < 30)
      left.resize(30, ' ');
    else
      left += "\n" + std::string(30, ' ');
    out += left + s.help + "\n";
  }
  out += "  --help                      show this help\n";
  return out;
}

bool ArgParser::asks_help(std::span<const std::string> args) const {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string a = expand(args[i]);
    if (a == "--help" || a == "-h") return true;
    if (a.size() < 3 || !a.starts_with("--") || a.find('=') != std::string::npos) continue;
    if (const Spec* spec = find(std::string_view(a).substr(2)); spec && spec->takes_value)
      ++i;  // skip its value
  }
  return false;
}

ParsedOrExit ArgParser::parse_or_help(std::span<const std::string> args,
                                      std::string_view command) const {
  return parse_or_help(args, command, std::cout, std::cerr);
}

ParsedOrExit ArgParser::parse_or_help(std::span<const std::string> args, std::string_view command,
                                      std::ostream& out, std::ostream& err) const {
  if (asks_help(args)) {
    out << help();
    return std::unexpected(0);
  }
  auto parsed = parse(args);
  if (!parsed) return std::unexpected(report_error(command, parsed.error(), err));
  return std::move(*parsed);
}

std::unexpected<Error> bad_option(const std::string& option, const std::string& message) {
  Error e{ErrorCode::invalid_argument, message};
  e.field = "--" + option;
  return std::unexpected(e);
}

void print_written(std::string_view command,
                   const std::vector<std::pair<std::string, std::string>>& written) {
  std::cout << "basso " << command << ": wrote\n";
  for (const auto& [path, what] : written) {
    std::string left = "  " + path;
    left.resize(std::max<std::size_t>(left.size() + 2, 40), ' ');
    std::cout << left << what << "\n";
  }
}

int report_error(std::string_view command, const Error& error) {
  return report_error(command, error, std::cerr);
}

int report_error(std::string_view command, const Error& error, std::ostream& err) {
  err << "basso " << command << ": error: " << error.to_string() << "\n";
  return exit_status(error.code);
}

}  // namespace basso::cli
