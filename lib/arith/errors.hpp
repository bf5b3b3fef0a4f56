// Error types and the tool's exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace enrich {

/// Exit codes of every `enrich` command.
enum ExitCode : int {
  exit_ok = 0,            ///< everything computed; every check holds
  exit_check_failed = 1,  ///< a check does not hold (the report says which)
  exit_bad_input = 2,     ///< the scene or the command line is wrong: nothing computed
  exit_write_failed = 3,  ///< a report could not be written (no partial file is left)
  exit_breakdown = 4,     ///< a floating engine produced a non-finite value
  exit_internal = 5,      ///< a bug: please report it
};

/// Bad input: one line that names the field (or point) and the value.
struct BadInput : std::runtime_error {
  BadInput(const std::string& field, const std::string& value, const std::string& why)
      : std::runtime_error(field + " = " + value + ": " + why), field(field), value(value) {}
  std::string field, value;
};

/// A floating engine produced NaN or ±inf: never printed as a result.
struct NumericalBreakdown : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace enrich
