#include "arith/engine_spec.hpp"

#include "arith/errors.hpp"

#include <algorithm>
#include <cctype>

namespace enrich {

std::optional<EngineSpec> EngineSpec::parse(const std::string& text) {
  if (text == "double") return EngineSpec{Kind::double_, 0};
  if (text == "long-double") return EngineSpec{Kind::long_double, 0};
  if (text == "exact") return EngineSpec{Kind::exact, 0};
  if (text.rfind("mpfr:", 0) == 0) {
    const std::string digits = text.substr(5);
    if (digits.empty() || digits.size() > 6) return std::nullopt;
    for (char c : digits)
      if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    const unsigned bits = static_cast<unsigned>(std::stoul(digits));
    if (bits < mpfr_min_bits || bits > mpfr_max_bits) return std::nullopt;
    return EngineSpec{Kind::mpfr, bits};
  }
  return std::nullopt;
}

std::string EngineSpec::refusal(const std::string& text) {
  const std::string grammar = "double, long-double, exact or mpfr:BITS with " + std::to_string(mpfr_min_bits) +
                              " ≤ BITS ≤ " + std::to_string(mpfr_max_bits);
  if (text.rfind("mpfr:", 0) == 0) {
    const std::string digits = text.substr(5);
    const bool numeric = !digits.empty() && std::all_of(digits.begin(), digits.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c)) != 0;
    });
    if (numeric) return "MPFR precision outside " + std::to_string(mpfr_min_bits) + " ≤ BITS ≤ " +
                        std::to_string(mpfr_max_bits);
    return "mpfr:BITS needs a whole number of bits, " + std::to_string(mpfr_min_bits) + " ≤ BITS ≤ " +
           std::to_string(mpfr_max_bits);
  }
  return "unknown engine: expected " + grammar;
}

EngineSpec EngineSpec::parse_or_throw(const std::string& field, const std::string& text) {
  const auto e = parse(text);
  if (!e) throw BadInput(field, text, refusal(text));
  return *e;
}

std::string EngineSpec::name() const {
  switch (kind) {
    case Kind::double_: return "double";
    case Kind::long_double: return "long-double";
    case Kind::exact: return "exact";
    case Kind::mpfr: return "mpfr:" + std::to_string(bits);
  }
  return "?";
}

unsigned EngineSpec::precision() const {
  switch (kind) {
    case Kind::double_: return 53;
    case Kind::long_double: return 64;
    case Kind::exact: return 0;
    case Kind::mpfr: return bits;
  }
  return 0;
}

}  // namespace enrich
