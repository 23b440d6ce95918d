#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

/// A small command-line parser shared by the ecgrasp apps (not installed, not library API).
namespace ecgrasp::cli {

class ArgParser {
 public:
  /// `usage` is the first help line ("ecgrasp-graph ECE_FILE [options]"), `description` the
  /// paragraph under it, `epilog` what follows the option list (exit codes, examples).
  ArgParser(std::string usage, std::string description, std::string epilog);

  /// A switch without a value.
  void AddFlag(const std::string& name, const std::string& help);
  /// An option taking one value; repeatable ones keep every value.
  void AddOption(const std::string& name, const std::string& value_name, const std::string& help,
                 bool repeatable = false);

  /// Parses argv. Returns false and sets *error on an unknown option, a missing value or a
  /// repeated non-repeatable option. "--help" / "-h" set help_requested().
  bool Parse(int argc, const char* const* argv, std::string* error);

  bool help_requested() const { return help_requested_; }
  bool Has(const std::string& name) const;
  /// The (last) value of an option, or `fallback` when absent.
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  std::vector<std::string> GetAll(const std::string& name) const;
  /// The value as an integer in [min, max]. @throws std::invalid_argument naming the option.
  int GetInt(const std::string& name, int fallback, int min, int max) const;
  /// The value as a finite number in [min, max]. @throws std::invalid_argument naming the
  /// option.
  double GetDouble(const std::string& name, double fallback, double min, double max) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

  std::string Help() const;

  /// Parses argv for program `name`: on a parse error prints "name: error" to stderr and
  /// returns 2; on --help prints the help and returns 0; otherwise returns nullopt (go on).
  std::optional<int> ParseOrExitCode(const std::string& name, int argc, const char* const* argv);

 private:
  struct Spec {
    std::string value_name;  // empty for flags
    std::string help;
    bool repeatable = false;
  };
  std::string usage_;
  std::string description_;
  std::string epilog_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positionals_;
  bool help_requested_ = false;
};

/// A random seed given as `option`'s value: a decimal integer in [0, 2^64).
/// @throws std::invalid_argument naming the option otherwise.
std::uint64_t ParseSeed(const std::string& option, const std::string& text);

/// Runs an app's Run(argc, argv): the one place that catches exceptions, printing
/// "name: what" to stderr and returning 2.
int Main(const char* name, int argc, char** argv, int (*run)(int, const char* const*));

}  // namespace ecgrasp::cli
