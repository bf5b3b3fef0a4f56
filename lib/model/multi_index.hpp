// The complete polynomial basis of total degree m in d variables, the
// d-dimensional P(z) of (2.4): the monomials z^a = z_1^a_1 ⋯ z_d^a_d with
// |a| = a_1 + ⋯ + a_d ≤ m, C(m + d, d) of them, in graded order (degree, then
// a_1 descending, then a_2, …: for d = 2, m = 2 the order is 1, z₁, z₂, z₁²,
// z₁z₂, z₂²). For d = 1 it is (1, z, …, z^m), the basis of the 1D chain.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace enrich {

/// The largest dimension a point cloud may have.
inline constexpr int max_dimension = 3;

using Exponent = std::array<int, max_dimension>;

class MultiIndices {
 public:
  MultiIndices(int d, int m) : d_(d), m_(m) {
    if (d < 1 || d > max_dimension) throw std::invalid_argument("dimension " + std::to_string(d) + " is not 1, 2 or 3");
    if (m < 0) throw std::invalid_argument("degree " + std::to_string(m) + " is negative");
    for (int degree = 0; degree <= m; ++degree) add_degree(degree);
    parent_.assign(exponents_.size(), -1);
    step_.assign(exponents_.size(), -1);
    for (std::size_t a = 1; a < exponents_.size(); ++a) {
      // z^a = z^(a − e_i) z_i for the first variable i with a_i > 0.
      Exponent e = exponents_[a];
      int i = 0;
      while (e[static_cast<std::size_t>(i)] == 0) ++i;
      --e[static_cast<std::size_t>(i)];
      parent_[a] = index_of(e);
      step_[a] = i;
    }
  }

  int dimension() const { return d_; }
  int degree() const { return m_; }
  /// C(m + d, d), the length of P(z).
  int size() const { return static_cast<int>(exponents_.size()); }
  const Exponent& operator[](int a) const { return exponents_[static_cast<std::size_t>(a)]; }
  int total_degree(int a) const {
    int s = 0;
    for (int i = 0; i < d_; ++i) s += (*this)[a][static_cast<std::size_t>(i)];
    return s;
  }

  /// The position of exponent e in P, or −1 when |e| > m.
  int index_of(const Exponent& e) const {
    for (std::size_t a = 0; a < exponents_.size(); ++a)
      if (exponents_[a] == e) return static_cast<int>(a);
    return -1;
  }
  /// The position of z_i (−1 when m = 0) and of z_i z_k (−1 when m < 2).
  int linear(int i) const { return index_of(unit(i)); }
  int quadratic(int i, int k) const {
    Exponent e = unit(i);
    ++e[static_cast<std::size_t>(k)];
    return index_of(e);
  }

  /// P(z) into out[0..size()): each monomial one product from an earlier one
  /// (exact in rationals; one rounding each in floating point).
  template <class S>
  void values(const S* z, S* out) const {
    out[0] = S(1);
    for (std::size_t a = 1; a < exponents_.size(); ++a)
      out[a] = out[static_cast<std::size_t>(parent_[a])] * z[step_[a]];
  }

  /// The monomial's name: "1", "x", "x^2 y", with the variables `names`.
  std::string name(int a, const char* const* names) const {
    std::string s;
    for (int i = 0; i < d_; ++i) {
      const int p = (*this)[a][static_cast<std::size_t>(i)];
      if (p == 0) continue;
      if (!s.empty()) s += ' ';
      s += names[i];
      if (p > 1) s += '^' + std::to_string(p);
    }
    return s.empty() ? "1" : s;
  }

 private:
  static Exponent unit(int i) {
    Exponent e{};
    e[static_cast<std::size_t>(i)] = 1;
    return e;
  }
  // The exponents of one degree, a_1 descending, then a_2 descending, ….
  void add_degree(int degree) {
    Exponent e{};
    fill(e, 0, degree);
  }
  void fill(Exponent& e, int i, int left) {
    if (i == d_ - 1) {
      e[static_cast<std::size_t>(i)] = left;
      exponents_.push_back(e);
      return;
    }
    for (int p = left; p >= 0; --p) {
      e[static_cast<std::size_t>(i)] = p;
      fill(e, i + 1, left - p);
    }
    e[static_cast<std::size_t>(i)] = 0;
  }

  int d_, m_;
  std::vector<Exponent> exponents_;
  std::vector<int> parent_, step_;
};

}  // namespace enrich
