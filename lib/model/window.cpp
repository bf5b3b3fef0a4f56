#include "model/window.hpp"

#include <algorithm>

namespace enrich {

namespace {

using Poly = std::vector<Rational>;  // lowest degree first

void trim(Poly& p) {
  while (!p.empty() && p.back() == 0) p.pop_back();
}

Poly multiply(const Poly& a, const Poly& b) {
  if (a.empty() || b.empty()) return {};
  Poly out(a.size() + b.size() - 1, Rational(0));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  return out;
}

Poly power_of(const Poly& a, int n) {
  Poly out{Rational(1)};
  for (int i = 0; i < n; ++i) out = multiply(out, a);
  return out;
}

Poly derivative(const Poly& p) {
  Poly out;
  for (std::size_t i = 1; i < p.size(); ++i) out.push_back(p[i] * static_cast<long>(i));
  return out;
}

Rational at(const Poly& p, const Rational& x) {
  Rational v(0);
  for (std::size_t i = p.size(); i-- > 0;) v = v * x + p[i];
  return v;
}

/// p(1 − s) as a polynomial in s: Σ_n a_n (1 − s)^n.
Poly shifted_to_s(const Poly& p) {
  Poly out;
  const Poly one_minus_s{Rational(1), Rational(-1)};
  for (std::size_t n = 0; n < p.size(); ++n) {
    const Poly term = power_of(one_minus_s, static_cast<int>(n));
    if (out.size() < term.size()) out.resize(term.size(), Rational(0));
    for (std::size_t i = 0; i < term.size(); ++i) out[i] += p[n] * term[i];
  }
  trim(out);
  return out;
}

/// The remainder of a by b (b ≠ 0), exactly.
Poly remainder(Poly a, const Poly& b) {
  trim(a);
  while (a.size() >= b.size() && !a.empty()) {
    const Rational f = a.back() / b.back();
    const std::size_t shift = a.size() - b.size();
    for (std::size_t i = 0; i < b.size(); ++i) a[shift + i] -= f * b[i];
    a.pop_back();
    trim(a);
  }
  return a;
}

int sign_changes(const std::vector<Poly>& sturm, const Rational& x) {
  int changes = 0, last = 0;
  for (const auto& p : sturm) {
    const Rational v = at(p, x);
    const int s = v > 0 ? 1 : v < 0 ? -1 : 0;
    if (s != 0 && last != 0 && s != last) ++changes;
    if (s != 0) last = s;
  }
  return changes;
}

/// p / (r − x), exactly, for p(x) = 0 (synthetic division).
Poly deflate(const Poly& p, const Rational& x) {
  Poly q(p.size() - 1, Rational(0));
  Rational carry(0);
  for (std::size_t i = p.size(); i-- > 1;) {
    carry = carry * x + p[i];
    q[i - 1] = carry;
  }
  return q;
}

/// True when p > 0 on the open interval (lo, hi): p(mid) > 0 and no root
/// inside, by the Sturm sequence's count of distinct roots on (lo, hi] of p
/// with its roots at lo and hi divided out (Sturm's count needs p ≠ 0 at the
/// ends; it holds for p with multiple roots).
bool positive_inside(const Poly& p0, const Rational& lo, const Rational& hi) {
  Poly p = p0;
  trim(p);
  if (p.empty()) return false;
  if (at(p, (lo + hi) / 2) <= 0) return false;
  for (const Rational& end : {lo, hi})
    while (at(p, end) == 0) p = deflate(p, end);
  std::vector<Poly> sturm{p, derivative(p)};
  trim(sturm[1]);
  while (!sturm.back().empty()) {
    Poly r = remainder(sturm[sturm.size() - 2], sturm.back());
    for (auto& c : r) c = -c;
    sturm.push_back(r);
  }
  sturm.pop_back();
  return sign_changes(sturm, lo) == sign_changes(sturm, hi);
}

/// The order of the first derivative of a − b that is nonzero at x, minus
/// one: a − b vanishes there with its derivatives up to that order (C^s).
int agreement(Poly a, Poly b, const Rational& x, int cap) {
  if (b.size() > a.size()) a.resize(b.size(), Rational(0));
  for (std::size_t i = 0; i < b.size(); ++i) a[i] -= b[i];
  trim(a);
  for (int k = 0; k <= cap; ++k) {
    if (at(a, x) != 0) return k - 1;
    a = derivative(a);
  }
  return cap;
}

Poly integers(std::initializer_list<long> c) {
  Poly out;
  for (long v : c) out.emplace_back(v);
  return out;
}

}  // namespace

Window::Window(WindowKind kind) : kind_(kind) {
  const Poly one_minus_r{Rational(1), Rational(-1)};
  switch (kind) {
    case WindowKind::cubic_spline:  // the cubic B-spline on [−1, 1]
      set_pieces({Rational(1, 2), Rational(1)},
                 {{Rational(2, 3), 0, -4, 4}, {Rational(4, 3), -4, 4, Rational(-4, 3)}});
      return;
    case WindowKind::quartic_spline:
      set_pieces({Rational(1)}, {integers({1, 0, -6, 8, -3})});
      return;
    case WindowKind::wendland_c2:  // ψ_{3,1} = (1 − r)⁴ (4r + 1)
      set_pieces({Rational(1)}, {multiply(power_of(one_minus_r, 4), integers({1, 4}))});
      return;
    case WindowKind::wendland_c4:  // ψ_{3,2} = (1 − r)⁶ (35r² + 18r + 3)
      set_pieces({Rational(1)}, {multiply(power_of(one_minus_r, 6), integers({3, 18, 35}))});
      return;
    case WindowKind::wendland_c6:  // ψ_{3,3} = (1 − r)⁸ (32r³ + 25r² + 8r + 1)
      set_pieces({Rational(1)}, {multiply(power_of(one_minus_r, 8), integers({1, 8, 25, 32}))});
      return;
    case WindowKind::gaussian:
      pieces_ = {WindowPiece{Rational(1), false, {}, {}}};
      smoothness_ = 0;
      return;
    case WindowKind::power:
    case WindowKind::piecewise: break;
  }
  throw std::logic_error("this window needs its parameters (Window::power, Window::piecewise)");
}

Window Window::power(int a, int b) {
  if (a < 1 || b < 1 || static_cast<long>(a) * b > max_degree)
    throw std::invalid_argument("needs integers a, b >= 1 with a·b <= " + std::to_string(max_degree));
  Window w;
  w.kind_ = WindowKind::power;
  w.power_a_ = a;
  w.power_b_ = b;
  Poly base(static_cast<std::size_t>(a) + 1, Rational(0));
  base[0] = 1;
  base[static_cast<std::size_t>(a)] = -1;
  w.set_pieces({Rational(1)}, {power_of(base, b)});
  return w;
}

Window Window::piecewise(const std::vector<Rational>& ends, const std::vector<std::vector<Rational>>& in_r) {
  Window w;
  w.kind_ = WindowKind::piecewise;
  w.set_pieces(ends, in_r);
  return w;
}

Window Window::gaussian_shape(const Rational& c, bool shifted) {
  if (c <= 0) throw std::invalid_argument("the Gaussian's shape c must be > 0");
  Window w = gaussian_decay(1 / (c * c), shifted);
  w.shape_ = c;
  return w;
}

Window Window::gaussian_decay(const Rational& a, bool shifted) {
  if (a <= 0) throw std::invalid_argument("the Gaussian's decay a must be > 0");
  Window w(WindowKind::gaussian);
  w.shape_.reset();
  w.decay_ = a;
  w.shifted_ = shifted;
  w.smoothness_ = shifted ? 0 : -1;
  return w;
}

void Window::set_pieces(const std::vector<Rational>& ends, const std::vector<std::vector<Rational>>& in_r) {
  if (ends.empty() || ends.size() != in_r.size())
    throw std::invalid_argument("needs one coefficient list per piece (" + std::to_string(ends.size()) + " ends, " +
                                std::to_string(in_r.size()) + " pieces)");
  Rational lo(0);
  for (const auto& e : ends) {
    if (!(e > lo)) throw std::invalid_argument("piece ends must increase from 0: " + rational_string(e));
    lo = e;
  }
  if (ends.back() != 1) throw std::invalid_argument("the last piece must end at r = 1, not " + rational_string(ends.back()));
  pieces_.clear();
  lo = 0;
  for (std::size_t p = 0; p < ends.size(); ++p) {
    Poly r = in_r[p];
    trim(r);
    if (static_cast<int>(r.size()) - 1 > max_degree)
      throw std::invalid_argument("piece " + std::to_string(p + 1) + " has degree " + std::to_string(r.size() - 1) +
                                  " > " + std::to_string(max_degree));
    const bool last = p + 1 == ends.size();
    const Rational end_value = at(r, ends[p]);
    if (!positive_inside(r, lo, ends[p]) || (p == 0 && at(r, Rational(0)) <= 0) || end_value < 0 ||
        (!last && end_value == 0))
      throw std::invalid_argument("φ must be > 0 for |z| < 1; piece " + std::to_string(p + 1) + " on (" +
                                  rational_string(lo) + ", " + rational_string(ends[p]) + "] is not");
    if (last && lo * 2 < 1 && kind_ != WindowKind::quartic_spline) {
      // The last piece's s-form is exact near the edge but cancels near the
      // centre ((1 − r²)³ = 8s³ − 12s⁴ + 6s⁵ − s⁶): it is evaluated in r up
      // to r = 1/2 and in s beyond (the quartic spline keeps its s-form
      // everywhere, its reports were published with it).
      pieces_.push_back(WindowPiece{Rational(1, 2), false, r, r});
    }
    pieces_.push_back(WindowPiece{ends[p], last, last ? shifted_to_s(r) : r, r});
    lo = ends[p];
  }
  // C^s: odd r-derivatives at 0 (φ(|z|) is even), the joins, and the zero
  // function outside r = 1.
  constexpr int cap = 2 * max_degree + 2;
  int s = cap;
  const Poly& first = pieces_.front().in_r;
  for (std::size_t n = 1; n < first.size(); n += 2)
    if (first[n] != 0) {
      s = std::min(s, static_cast<int>(n) - 1);
      break;
    }
  for (std::size_t p = 0; p + 1 < pieces_.size(); ++p)
    s = std::min(s, agreement(pieces_[p].in_r, pieces_[p + 1].in_r, pieces_[p].end, cap));
  s = std::min(s, agreement(pieces_.back().in_r, {}, Rational(1), cap));
  smoothness_ = s;
}

int Window::degree() const {
  if (kind_ == WindowKind::gaussian) throw std::logic_error("the " + name() + " window is not piecewise polynomial");
  int d = 0;
  for (const auto& p : pieces_) d = std::max(d, static_cast<int>(p.c.size()) - 1);
  return d;
}

bool Window::weighs_edge() const {
  if (open_) return false;
  if (kind_ == WindowKind::gaussian) return !shifted_;
  Rational sum(0);  // the last piece, Σ c_n r^n in r = |z|, at r = 1
  for (const auto& c : pieces_.back().in_r) sum += c;
  return sum > 0;
}

std::vector<std::string> Window::breakpoints() const {
  std::vector<std::string> out;
  for (std::size_t p = 0; p < pieces_.size(); ++p)  // not where the same polynomial goes on
    if (p + 1 == pieces_.size() || pieces_[p].in_r != pieces_[p + 1].in_r) out.push_back(rational_string(pieces_[p].end));
  return out;
}

std::optional<Window> Window::parse(const std::string& name) {
  if (name == "cubic-spline") return Window(WindowKind::cubic_spline);
  if (name == "quartic-spline") return Window(WindowKind::quartic_spline);
  if (name == "wendland-c2") return Window(WindowKind::wendland_c2);
  if (name == "wendland-c4") return Window(WindowKind::wendland_c4);
  if (name == "wendland-c6") return Window(WindowKind::wendland_c6);
  if (name == "gaussian") return Window(WindowKind::gaussian);
  return std::nullopt;
}

std::vector<std::string> Window::names() {
  return {"cubic-spline", "quartic-spline", "wendland-c2", "wendland-c4", "wendland-c6", "gaussian"};
}

std::vector<std::string> Window::families() {
  auto out = names();
  out.push_back("power");
  out.push_back("piecewise");
  return out;
}

std::string Window::name() const {
  switch (kind_) {
    case WindowKind::cubic_spline: return "cubic-spline";
    case WindowKind::quartic_spline: return "quartic-spline";
    case WindowKind::wendland_c2: return "wendland-c2";
    case WindowKind::wendland_c4: return "wendland-c4";
    case WindowKind::wendland_c6: return "wendland-c6";
    case WindowKind::power: return "power(" + std::to_string(power_a_) + "," + std::to_string(power_b_) + ")";
    case WindowKind::piecewise: {
      std::string text = "piecewise(";
      for (std::size_t p = 0; p < pieces_.size(); ++p) {
        text += (p ? ";" : "") + rational_string(pieces_[p].end) + ":";
        for (std::size_t n = 0; n < pieces_[p].in_r.size(); ++n) text += (n ? "," : "") + rational_string(pieces_[p].in_r[n]);
      }
      return text + ")";
    }
    case WindowKind::gaussian:
      if (shape_ && *shape_ == Rational(2, 5) && shifted_) return "gaussian";
      return std::string("gaussian(") + (shape_ ? "shape=" + rational_string(*shape_) : "decay=" + rational_string(decay_)) +
             (shifted_ ? ",shifted)" : ",cut)");
  }
  return "?";
}

}  // namespace enrich
