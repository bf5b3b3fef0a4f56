#include "model/cloud_window.hpp"

#include "model/compose_linear.hpp"

namespace enrich {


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
  squares.back().c = compose_linear(squares.back().c, Rational(1), Rational(-1));  // in t = 1 − s
  while (!squares.back().c.empty() && squares.back().c.back() == 0) squares.back().c.pop_back();
  if (squares.back().c.empty()) squares.back().c.push_back(Rational(0));
  squares_ = std::move(squares);
  in_squares_ = true;
}

}  // namespace enrich
