// The engines a scene or a command line can ask for: "double", "long-double",
// "exact" (GMP rationals) and "mpfr:BITS" (MPFR at BITS bits or the nearest
// precision above that Boost can set).
#pragma once

#include <optional>
#include <string>

namespace enrich {

struct EngineSpec {
  enum class Kind { double_, long_double, exact, mpfr };
  Kind kind = Kind::double_;
  unsigned bits = 0;  ///< requested MPFR bits

  static std::optional<EngineSpec> parse(const std::string& text);
  /// Why `text` is not an engine: the one message every reader of an engine
  /// name (scene fields and command-line options alike) prints.
  static std::string refusal(const std::string& text);
  /// parse(), or BadInput naming `field`, `text` and refusal(text).
  static EngineSpec parse_or_throw(const std::string& field, const std::string& text);
  std::string name() const;
  bool exact() const { return kind == Kind::exact; }
  /// Working bits (0 for exact): used to pick the highest-precision twin.
  unsigned precision() const;
  friend bool operator==(const EngineSpec&, const EngineSpec&) = default;
};

inline constexpr unsigned mpfr_min_bits = 16, mpfr_max_bits = 65536;

}  // namespace enrich
