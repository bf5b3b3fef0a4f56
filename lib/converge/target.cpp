#include "converge/target.hpp"

#include "arith/errors.hpp"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace enrich::converge {

namespace {
bool all_digits(const std::string& s) {
  if (s.empty() || s.size() > 3) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}
}  // namespace

std::string Target::known_names() {
  return "poly-m, poly-m+1, poly:D, sin, exp, atan50, expr:TEXT (muparser, double only)";
}

Target Target::parse(const std::string& name, int m, const std::string& field) {
  Target t;
  t.name_ = name;
  if (name == "poly-m" || name == "poly-m+1") {
    t.degree_ = name == "poly-m" ? m : m + 1;
  } else if (name.rfind("poly:", 0) == 0) {
    const std::string d = name.substr(5);
    if (!all_digits(d) || std::stoi(d) > 60)
      throw BadInput(field, name, "poly:D needs a degree D between 0 and 60");
    t.degree_ = std::stoi(d);
  } else if (name == "sin") {
    t.kind_ = TargetKind::sine;
  } else if (name == "exp") {
    t.kind_ = TargetKind::exponential;
  } else if (name == "atan50") {
    t.kind_ = TargetKind::steep_atan;
  } else if (name.rfind("expr:", 0) == 0) {
    t.kind_ = TargetKind::expression;
    t.parser_ = std::make_shared<mu::Parser>();
    t.variable_ = std::make_shared<double>(0.5);
    try {
      t.parser_->DefineVar("x", t.variable_.get());
      t.parser_->SetExpr(name.substr(5));
      (void)t.parser_->Eval();  // muparser checks the syntax on the first evaluation
    } catch (const mu::Parser::exception_type& e) {
      throw BadInput(field, name, "muparser: " + e.GetMsg());
    }
  } else {
    throw BadInput(field, name, "unknown target (" + known_names() + ")");
  }
  return t;
}

int Target::max_derivative() const {
  switch (kind_) {
    case TargetKind::polynomial: return 30;
    case TargetKind::sine:
    case TargetKind::exponential: return 30;
    case TargetKind::steep_atan: return 3;
    case TargetKind::expression: return 1;
  }
  return 0;
}

// muparser evaluates in double; the derivative is its Diff, the fourth-order
// central difference (−f(x+2δ) + 8f(x+δ) − 8f(x−δ) + f(x−2δ))/(12δ). The
// step δ = 1e-3·max(1, |x|) is near the optimum ε^(1/5) for that formula:
// truncation ≈ δ⁴|u⁽⁵⁾|/30 ≈ 3e-14|u⁽⁵⁾|, rounding ≈ ε|u|/δ ≈ 2e-13|u|.
double Target::expression_derivative(double x, int k) const {
  try {
    if (k == 0) {
      *variable_ = x;
      return parser_->Eval();
    }
    return parser_->Diff(variable_.get(), x, 1e-3 * std::max(1.0, std::abs(x)));
  } catch (const mu::Parser::exception_type& e) {
    throw BadInput("target", name_, "muparser: " + e.GetMsg());
  }
}

}  // namespace enrich::converge
