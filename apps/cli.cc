#include "cli.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "ecgrasp/io/text_file.h"

namespace ecgrasp::cli {

ArgParser::ArgParser(std::string usage, std::string description, std::string epilog)
    : usage_(std::move(usage)), description_(std::move(description)), epilog_(std::move(epilog)) {}

void ArgParser::AddFlag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{"", help, false};
}

void ArgParser::AddOption(const std::string& name, const std::string& value_name,
                          const std::string& help, bool repeatable) {
  order_.push_back(name);
  specs_[name] = Spec{value_name, help, repeatable};
}

bool ArgParser::Parse(int argc, const char* const* argv, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      help_requested_ = true;
      continue;
    }
    if (arg.size() < 2 || arg.compare(0, 2, "--") != 0) {
      positionals_.push_back(arg);
      continue;
    }
    std::string value;
    bool has_inline_value = false;
    if (const size_t eq = arg.find('='); eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_inline_value = true;
    }
    const auto spec = specs_.find(arg);
    if (spec == specs_.end()) {
      *error = "unknown option " + arg + " (see --help)";
      return false;
    }
    if (spec->second.value_name.empty()) {
      if (has_inline_value) {
        *error = "option " + arg + " takes no value";
        return false;
      }
    } else if (!has_inline_value) {
      if (i + 1 >= argc) {
        *error = "option " + arg + " needs a value " + spec->second.value_name;
        return false;
      }
      value = argv[++i];
    }
    std::vector<std::string>& values = values_[arg];
    if (!values.empty() && !spec->second.repeatable) {
      *error = "option " + arg + " given twice";
      return false;
    }
    values.push_back(value);
  }
  return true;
}

bool ArgParser::Has(const std::string& name) const { return values_.count(name) != 0; }

std::string ArgParser::Get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second.back();
}

std::vector<std::string> ArgParser::GetAll(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

int ArgParser::GetInt(const std::string& name, int fallback, int min, int max) const {
  if (!Has(name)) return fallback;
  const std::string text = Get(name);
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || value < min || value > max) {
    throw std::invalid_argument("option " + name + ": expected an integer in [" +
                                std::to_string(min) + ", " + std::to_string(max) + "], got \"" +
                                text + "\"");
  }
  return static_cast<int>(value);
}

double ArgParser::GetDouble(const std::string& name, double fallback, double min,
                            double max) const {
  if (!Has(name)) return fallback;
  const std::string text = Get(name);
  const std::optional<double> value = io::ParseNumber(text);
  if (!value || *value < min || *value > max) {
    std::ostringstream range;
    range << "[" << min << ", " << max << "]";
    throw std::invalid_argument("option " + name + ": expected a number in " + range.str() +
                                ", got \"" + text + "\"");
  }
  return *value;
}

std::string ArgParser::Help() const {
  std::ostringstream out;
  out << "Usage: " << usage_ << "\n\n" << description_ << "\n\nOptions:\n";
  for (const std::string& name : order_) {
    const Spec& spec = specs_.at(name);
    std::string left = "  " + name;
    if (!spec.value_name.empty()) left += " " + spec.value_name;
    out << left;
    if (left.size() < 24) {
      out << std::string(24 - left.size(), ' ');
    } else {
      out << "\n" << std::string(24, ' ');
    }
    out << spec.help << "\n";
  }
  out << "  --help, -h            print this help and exit\n";
  if (!epilog_.empty()) out << "\n" << epilog_ << "\n";
  return out.str();
}

std::optional<int> ArgParser::ParseOrExitCode(const std::string& name, int argc,
                                              const char* const* argv) {
  std::string error;
  if (!Parse(argc, argv, &error)) {
    std::cerr << name << ": " << io::Printable(error, 1000) << "\n";
    return 2;
  }
  if (help_requested_) {
    std::cout << Help();
    return 0;
  }
  return std::nullopt;
}

std::uint64_t ParseSeed(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    if (text.empty() || text[0] == '-' || text[0] == '+') throw std::invalid_argument("");
    value = std::stoull(text, &used, 10);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw std::invalid_argument("option " + option + ": expected an integer in [0, 2^64), got \"" +
                                text + "\"");
  }
  return static_cast<std::uint64_t>(value);
}

int Main(const char* name, int argc, char** argv, int (*run)(int, const char* const*)) {
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::cerr << name << ": out of memory (an input larger than this machine can hold)\n";
    return 2;
  } catch (const std::exception& e) {
    // One line, whatever the message echoes of the input.
    std::cerr << name << ": " << io::Printable(e.what(), 1000) << "\n";
    return 2;
  }
}

}  // namespace ecgrasp::cli
