#include "model/cloud_window.hpp"

namespace enrich {

namespace {

/// q(t) = p(1 − t) for p given lowest degree first, by Horner in the
/// polynomial 1 − t: q = (⋯(p_n (1 − t) + p_(n−1))(1 − t) + ⋯) + p_0.
std::vector<Rational> at_one_minus(const std::vector<Rational>& p) {
  std::vector<Rational> q;
  for (std::size_t n = p.size(); n-- > 0;) {
    std::vector<Rational> next(q.size() + 1, Rational(0));
    for (std::size_t i = 0; i < q.size(); ++i) {
      next[i] += q[i];
      next[i + 1] -= q[i];
    }
    next[0] += p[n];
    q = std::move(next);
  }
  while (!q.empty() && q.back() == 0) q.pop_back();
  return q;
}

}  // namespace

CloudWindow::CloudWindow(Window window, WindowForm form) : window_(std::move(window)), form_(form) {
  if (form_ != WindowForm::radial || !window_.is_rational()) return;
  // φ is a polynomial in r² on a piece when its odd coefficients vanish.
  std::vector<SquarePiece> squares;
  for (const WindowPiece& piece : window_.pieces()) {
    SquarePiece sp{piece.end * piece.end, false, {}};
    for (std::size_t n = 0; n < piece.in_r.size(); ++n) {
      if (n % 2 == 1) {
        if (piece.in_r[n] != 0) return;
      } else {
        sp.c.push_back(piece.in_r[n]);
      }
    }
    squares.push_back(std::move(sp));
  }
  squares.back().in_t = true;
  squares.back().c = at_one_minus(squares.back().c);
  if (squares.back().c.empty()) squares.back().c.push_back(Rational(0));
  squares_ = std::move(squares);
  in_squares_ = true;
}

}  // namespace enrich
