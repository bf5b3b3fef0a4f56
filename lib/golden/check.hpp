// `enrich golden check` and `enrich golden compare`: every golden value set
// beside a recomputed one (this engine's, or another code's from a CSV), its
// error in ulps of the correctly rounded value, and its allowance
// (allowance.hpp); a table per quantity.
#pragma once

#include "arith/engine_spec.hpp"
#include "golden/golden_file.hpp"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace enrich::golden {

struct Comparison {
  std::string x, quantity, indices;  ///< x as "n/d"; indices as "i;k"
  Rational exact, computed;
  Rational allowance, scale;  ///< |computed − exact| ≤ allowance must hold
  bool provided = true;       ///< compare: the other code gave this value
  bool exceeded() const { return provided && abs(Rational(computed - exact)) > allowance; }
};

struct Outcome {
  std::string golden, engine;
  unsigned bits = 0;  ///< precision the ulps are counted in; 0 for the exact engine
  long points = 0;
  std::vector<Comparison> values;
  std::vector<std::string> problems;  ///< failures that are not a value (stale file, missing rows)
  std::vector<std::string> notes;     ///< informative lines
  long exceeded() const;
  long compared() const;  ///< values given (all for check, the CSV's for compare)
  bool failed() const { return exceeded() > 0 || !problems.empty(); }
};

/// Recomputes every value of the golden file in `engine` (exact: equality;
/// floating: within the per-value allowance). The scene is found at its
/// recorded path (from the working directory, else from the golden file's
/// directory or one above it) and must still have the recorded SHA-256.
Outcome check_golden(const std::string& golden_path, const EngineSpec& engine);
/// False for a file of MPFR reference values (a window that is not rational
/// at rational points, problem.reference), which the exact engine cannot check.
bool holds_exact_values(const std::string& golden_path);

/// Reads another code's values (CSV, the golden layout; its `double` column is
/// the value compared, its `exact` column may be empty) and compares them
/// with the golden values, against the allowances of this tool's double
/// engine at the same points.
Outcome compare_golden(const std::string& golden_path, const std::string& csv_path);

/// Per quantity: how many values, their largest and median error in ulps
/// (where the largest is, and its allowance), the largest error/allowance.
struct QuantitySummary {
  std::string quantity;
  long values = 0, zeros = 0, exceeded = 0;
  double max_ulps = 0, median_ulps = 0, worst_allowance_ulps = 0, max_error_over_allowance = 0;
  std::string worst_x, worst_indices;
};
std::vector<QuantitySummary> summarise(const Outcome& out);

/// The per-quantity table (values, max and median ulps, worst point, largest
/// error/allowance), then every value over its allowance (the first 20) and
/// the problems.
void print_outcome(std::ostream& os, const Outcome& out);

/// The same as JSON (`golden check|compare --report FILE`): the per-quantity
/// summaries, every value over its allowance (exact rationals as "n/d"), the
/// problems and notes.
nlohmann::json outcome_json(const Outcome& out);

}  // namespace enrich::golden
