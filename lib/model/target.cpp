#include "model/target.hpp"

#include "arith/errors.hpp"

#include <muParser.h>

#include <algorithm>
#include <cmath>

namespace enrich::model {

Target Target::polynomial(std::string name, std::vector<Rational> coefficients) {
  Target t;
  t.name_ = std::move(name);
  t.coefficients_ = std::move(coefficients);
  return t;
}

Target Target::parametrised(std::string name, TargetKind kind, const Rational& rate, const Rational& centre) {
  Target t;
  t.name_ = std::move(name);
  t.kind_ = kind;
  t.rate_ = rate;
  t.centre_ = centre;
  return t;
}

Target Target::sine(std::string name, const Rational& wave_number) {
  return parametrised(std::move(name), TargetKind::sine, wave_number, 0);
}

Target Target::exponential(std::string name, const Rational& rate) {
  return parametrised(std::move(name), TargetKind::exponential, rate, 0);
}

Target Target::atan_layer(std::string name, const Rational& steepness, const Rational& centre) {
  return parametrised(std::move(name), TargetKind::atan_layer, steepness, centre);
}

Target Target::expression(std::string name, const std::string& text, const std::string& field) {
  Target t;
  t.name_ = std::move(name);
  t.kind_ = TargetKind::expression;
  t.parser_ = std::make_shared<mu::Parser>();
  t.variable_ = std::make_shared<double>(0.5);
  try {
    t.parser_->DefineVar("x", t.variable_.get());
    t.parser_->SetExpr(text);
    (void)t.parser_->Eval();  // muparser checks the syntax on the first evaluation
  } catch (const mu::Parser::exception_type& e) {
    throw BadInput(field, t.name_, "muparser: " + e.GetMsg());
  }
  return t;
}

int Target::degree() const {
  for (std::size_t n = coefficients_.size(); n-- > 0;)
    if (coefficients_[n] != 0) return static_cast<int>(n);
  return 0;
}

int Target::max_derivative() const {
  switch (kind_) {
    case TargetKind::polynomial:
    case TargetKind::sine:
    case TargetKind::exponential: return 30;
    case TargetKind::atan_layer: return 3;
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

}  // namespace enrich::model
