// The basis of the polynomial space span{1, z, ..., z^m} that builds M(x)
// and α(x) in (2.4)–(2.8). N_j^ρ does not depend on this choice (a change of
// basis A turns M into A M Aᵀ, T into A T and α into A⁻ᵀ α, and
// N_j^ρ = αᵀ P φ is unchanged); only M, T and α, and so their conditioning
// in floating point, do.
//   scaled   — P((x − x_j)/ρ), the paper's form (default);
//   global   — P(x_j), monomials in the unscaled coordinate: the naive form,
//              whose ‖M⁻¹‖ grows under refinement (why the paper scales);
//   legendre — Legendre polynomials L_n(z) of z = (x − x_j)/ρ, same span,
//              orthogonal on the window's support [−1, 1].
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace enrich {

enum class Basis { scaled, global, legendre };

inline std::optional<Basis> parse_basis(const std::string& name) {
  if (name == "scaled") return Basis::scaled;
  if (name == "global") return Basis::global;
  if (name == "legendre") return Basis::legendre;
  return std::nullopt;
}

inline std::string basis_name(Basis b) {
  switch (b) {
    case Basis::scaled: return "scaled";
    case Basis::global: return "global";
    case Basis::legendre: return "legendre";
  }
  return "?";
}

inline const std::vector<Basis>& all_bases() {
  static const std::vector<Basis> bases{Basis::scaled, Basis::global, Basis::legendre};
  return bases;
}

}  // namespace enrich
