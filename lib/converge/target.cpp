#include "converge/target.hpp"

#include "arith/errors.hpp"

#include <cctype>

namespace enrich::converge {

namespace {
bool all_digits(const std::string& s) {
  if (s.empty() || s.size() > 3) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

// Σ_{n=0}^{D} x^n/(n+1).
Target harmonic_polynomial(const std::string& name, int degree) {
  std::vector<Rational> c;
  for (int n = 0; n <= degree; ++n) c.emplace_back(1, n + 1);
  return Target::polynomial(name, std::move(c));
}
}  // namespace

std::string target_names() {
  return "poly-m, poly-m+1, poly:D, sin, exp, atan50, expr:TEXT (muparser, double only)";
}

Target parse_target(const std::string& name, int m, const std::string& field) {
  if (name == "poly-m" || name == "poly-m+1") return harmonic_polynomial(name, name == "poly-m" ? m : m + 1);
  if (name.rfind("poly:", 0) == 0) {
    const std::string d = name.substr(5);
    if (!all_digits(d) || std::stoi(d) > 60)
      throw BadInput(field, name, "poly:D needs a degree D between 0 and 60");
    return harmonic_polynomial(name, std::stoi(d));
  }
  if (name == "sin") return Target::sine(name, 2);
  if (name == "exp") return Target::exponential(name, 1);
  if (name == "atan50") return Target::atan_layer(name, 50, Rational(1, 2));
  if (name.rfind("expr:", 0) == 0) return Target::expression(name, name.substr(5), field);
  throw BadInput(field, name, "unknown target (" + target_names() + ")");
}

}  // namespace enrich::converge
