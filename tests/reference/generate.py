#!/usr/bin/env python3
"""Reference values for the windows and the Section 3 constants, computed
outside the engine (in the spirit of Boost.Math's tools/ generators).

Nothing here shares code with lib/: the splines are their textbook piecewise
polynomials in r = |z| (not the engine's s = 1 - r form), differentiated
symbolically; the Gaussian is evaluated from its closed form with Python's
decimal module at 110 significant digits and printed to 100; mu, lambda and Q
come from their definitions in the paper, lambda from the sum in the proof of
Lemma 3.4 and checked here against the closed form (3.16).

Only the Python standard library is used. Regenerate with

    python3 tests/reference/generate.py tests/reference

which rewrites window_values.txt and lemma_constants.txt byte for byte.
"""
import sys
from decimal import Decimal, getcontext
from fractions import Fraction as F
from math import comb, factorial

getcontext().prec = 110
DIGITS = 100

# Textbook windows: pieces (r_hi, coefficients in r, lowest degree first).
CUBIC = [(F(1, 2), [F(2, 3), 0, F(-4), F(4)]),
         (F(1), [F(4, 3), F(-4), F(4), F(-4, 3)])]
QUARTIC = [(F(1), [F(1), 0, F(-6), F(8), F(-3)])]


def poly_mul(a, b):
    out = [F(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += F(x) * F(y)
    return out


def poly_pow(a, n):
    out = [F(1)]
    for _ in range(n):
        out = poly_mul(out, a)
    return out


# Wendland's psi_{3,1}, psi_{3,2}, psi_{3,3} as (1 - r)^l times their
# polynomial factor (Wendland 1995, unnormalised as ArborX writes them), the
# power family (1 - r^a)^b by the binomial theorem, and Compadre's cardinal
# cubic B-spline written as its two textbook pieces.
ONE_MINUS_R = [F(1), F(-1)]
WENDLAND = {"wendland-c2": [(F(1), poly_mul(poly_pow(ONE_MINUS_R, 4), [1, 4]))],
            "wendland-c4": [(F(1), poly_mul(poly_pow(ONE_MINUS_R, 6), [3, 18, 35]))],
            "wendland-c6": [(F(1), poly_mul(poly_pow(ONE_MINUS_R, 8), [1, 8, 25, 32]))]}


def power_window(a, b):
    c = [F(0)] * (a * b + 1)
    for i in range(b + 1):
        c[a * i] += F(comb(b, i) * (-1) ** i)
    return [(F(1), c)]


EXTRA = dict(WENDLAND)
EXTRA["power-2-3"] = power_window(2, 3)
EXTRA["power-1-4"] = power_window(1, 4)
EXTRA["compadre-cardinal-bspline"] = [(F(1, 2), [F(1), 0, F(-6), F(6)]), (F(1), [F(2), F(-6), F(6), F(-2)])]


def poly_derivative(c):
    return [i * c[i] for i in range(1, len(c))]


def spline(pieces, z, k):
    """d^k/dz^k phi(z) for the piecewise polynomial in r = |z|, and the
    condition scale sum |c_i| r^i of that polynomial (what a floating
    evaluation's rounding error is proportional to)."""
    r = abs(z)
    if r > 1:
        return F(0), F(0)
    for hi, c in pieces:
        if r <= hi:
            break
    for _ in range(k):
        c = poly_derivative(c)
    value = sum((F(ci) * r ** i for i, ci in enumerate(c)), F(0))
    scale = sum((abs(F(ci)) * r ** i for i, ci in enumerate(c)), F(0))
    # d/dz = sign(z) d/dr; at z = 0 the odd r-derivatives vanish (no linear term).
    return (-value if (z < 0 and k % 2 == 1) else value), scale


def gaussian(z):
    """(exp(-u) - exp(-1/c^2)) / (1 - exp(-1/c^2)), u = (z/c)^2, c = 2/5, |z| <= 1,
    and the condition scale (e^-u (1 + u) + e^-1/c^2) / (1 - e^-1/c^2): a
    relative error d in u moves e^-u by e^-u u d, the rounding of each
    exponential and of the difference adds e^-u and the tail."""
    if abs(z) > 1:
        return Decimal(0), Decimal(0)
    c = Decimal(2) / Decimal(5)
    zd = Decimal(z.numerator) / Decimal(z.denominator)
    u = (zd / c) ** 2
    tail = (-(1 / (c * c))).exp()
    return ((-u).exp() - tail) / (1 - tail), ((-u).exp() * (1 + u) + tail) / (1 - tail)


def ipow(x, n):
    """x^n for an integer n >= 0, with 0^0 = 1 (Decimal refuses 0 ** 0)."""
    out = Decimal(1)
    for _ in range(n):
        out *= x
    return out


def hermite(k, u):
    """The physicists' Hermite polynomial H_k(u) from its explicit sum
    k! sum_m (-1)^m (2u)^(k-2m) / (m! (k-2m)!)."""
    return sum(Decimal((-1) ** m * factorial(k)) / Decimal(factorial(m) * factorial(k - 2 * m)) * ipow(2 * u, k - 2 * m)
               for m in range(k // 2 + 1))


def gaussian_derivative(a, shifted, z, k):
    """d^k/dz^k of exp(-a z^2) (shifted: minus exp(-a), over 1 - exp(-a)) for
    |z| <= 1: (-sqrt a)^k H_k(sqrt a z) exp(-a z^2); and a condition scale,
    the sum of the absolute Hermite terms times exp(-a z^2) (1 + a z^2) times
    (k + 1), plus the tail for the value."""
    if abs(z) > 1:
        return Decimal(0), Decimal(0)
    ad = Decimal(a.numerator) / Decimal(a.denominator)
    zd = Decimal(z.numerator) / Decimal(z.denominator)
    root_a = ad.sqrt()
    u = root_a * zd
    e = (-(ad * zd * zd)).exp()
    tail = (-ad).exp() if shifted else Decimal(0)
    value = ipow(-root_a, k) * hermite(k, u) * e
    if k == 0:
        value -= tail
    value /= 1 - tail
    terms = sum(Decimal(factorial(k)) / Decimal(factorial(m) * factorial(k - 2 * m)) * ipow(2 * abs(u), k - 2 * m)
                for m in range(k // 2 + 1))
    scale = (ipow(root_a, k) * terms * e * (1 + ad * zd * zd) * (k + 1) + tail) / (1 - tail)
    return value, scale


GAUSSIANS = {"gaussian-decay-9/2-cut": (F(9, 2), False), "gaussian-shape-2/5-shifted": (F(25, 4), True)}


def decimal_text(d):
    if d == 0:
        return "0"
    return format(d, f".{DIGITS - 1}e")


def fraction_text(q):
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


Z = [F(0), F(1, 8), F(-1, 8), F(1, 4), F(3, 8), F(-7, 16), F(1, 2), F(-1, 2), F(9, 16),
     F(5, 8), F(3, 4), F(-3, 4), F(7, 8), F(15, 16), F(-31, 32), F(1), F(-1), F(17, 16)]


def window_lines():
    out = ["# window z k value scale  (value exact for the splines, to 100 significant digits for",
           "# the Gaussian; z are dyadic, so every engine receives them exactly; scale is the",
           "# condition scale of the closed form, see spline() and gaussian()). Generated by",
           "# tests/reference/generate.py; see its docstring."]
    for name, pieces in (("cubic-spline", CUBIC), ("quartic-spline", QUARTIC)):
        for z in Z:
            for k in range(3):
                value, scale = spline(pieces, z, k)
                out.append(f"{name} {fraction_text(z)} {k} {fraction_text(value)} {fraction_text(scale)}")
    for z in Z:
        value, scale = gaussian(z)
        out.append(f"gaussian {fraction_text(z)} 0 {decimal_text(value)} {format(scale, '.6e')}")
    for name, pieces in EXTRA.items():
        for z in Z:
            for k in range(3):
                value, scale = spline(pieces, z, k)
                out.append(f"{name} {fraction_text(z)} {k} {fraction_text(value)} {fraction_text(scale)}")
    for name, (a, shifted) in GAUSSIANS.items():
        for z in Z:
            for k in range(3):
                value, scale = gaussian_derivative(a, shifted, z, k)
                out.append(f"{name} {fraction_text(z)} {k} {decimal_text(value)} {format(scale, '.6e')}")
    return out


def mu(p, r, k):
    return F(factorial(r), factorial(r - (p + 1)) * factorial(p + 1 - k))


def lam(p, k, r):
    """lambda_{k,r} from the last display of the proof of Lemma 3.4."""
    total = F(0)
    for l in range(max(k - r + p + 1, 0), k + 1):
        total += comb(k, l) * F(factorial(r), factorial(r - k + l)) * mu(p, r - k + l, l)
    closed = F(factorial(r), factorial(r - k)) * sum(
        comb(k, l) * comb(r - k, p + 1 - l) for l in range(max(k - r + p + 1, 0), k + 1))
    assert total == closed, (p, k, r)  # (3.16) is the same number
    return total


def root(q, n):
    """q^(1/n) for a positive rational q, to the working precision."""
    return ((Decimal(q.numerator) / Decimal(q.denominator)).ln() / n).exp()


def Q(p, m, k):
    if m == p + 1:
        return Decimal(1)
    return min(root(lam(p, k, p + 1) / lam(p, k, r), r - (p + 1)) for r in range(p + 2, m + 1))


def corollary32(p, m):
    limit = Decimal(1)
    for r in range(p + 2, m + 1):
        limit = min(limit, root(F(1, comb(r, p + 1)), r - (p + 1)))
    return limit


def constant_lines():
    out = ["# mu p r k value | lambda p k r value | Q p m k value | corollary32 p m value",
           "# mu and lambda exact, Q and the Corollary 3.2 limit to 100 significant digits.",
           "# Generated by tests/reference/generate.py; see its docstring."]
    for p in range(1, 6):
        for r in range(p + 1, p + 8):
            for k in range(0, p + 1):
                out.append(f"mu {p} {r} {k} {fraction_text(mu(p, r, k))}")
        for k in range(0, p + 1):
            for r in range(p + 1, p + 8):
                out.append(f"lambda {p} {k} {r} {fraction_text(lam(p, k, r))}")
        for m in range(p + 1, p + 6):
            for k in range(0, p + 1):
                out.append(f"Q {p} {m} {k} {decimal_text(Q(p, m, k))}")
            out.append(f"corollary32 {p} {m} {decimal_text(corollary32(p, m))}")
    return out


def main(folder):
    for name, lines in (("window_values.txt", window_lines()), ("lemma_constants.txt", constant_lines())):
        with open(f"{folder}/{name}", "w") as f:
            f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
