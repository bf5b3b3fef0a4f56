#!/usr/bin/env python3
"""Hold `enrich eval --engine exact` on point clouds against an independent computation.

    ENRICH=build/bin/enrich python3 tests/reference/clouds.py [SCENE...]

Shares no code with lib/: the scene is read here (tomllib, fractions), the
windows are the textbook forms of generate.py (the window reference; Wendland's are
written here from data/README.md's formula and held equal to generate.py's), and MLS is computed in the global
monomials p(xi) = xi^a (|a| <= m), without a frozen centre (Belytschko's form):

    A(y) = sum_j w_j(y) p(x_j) p(x_j)^T,   v(y) = A(y)^-1 p(y),
    N_j(y) = w_j(y) p(x_j)^T v(y),
    d_i v = A^-1 (d_i p - d_i A v),
    d_ik v = A^-1 (d_ik p - d_i A d_k v - d_k A d_i v - d_ik A v),

N_j's gradient and Hessian by the product rule, and the GMLS coefficients
c_j = w_j p(x_j)^T A^-1 D p(x) for D = 1, d_i, d_ik (enrich computes them in the
scaled basis with a frozen centre: the results must agree exactly). Every value
enrich prints (N, gradient, Hessian, diffuse) must equal the reference string
for string, the particle set must be the same, and a singular point must be
singular here (exact rank below C(m + d, d)).

Default scenes: every scene of data/scenes/cloud whose window is rational.
Exit 0 with a one-line summary, 1 naming the first mismatch.

    ENRICH=build/bin/enrich python3 tests/reference/clouds.py --golden [GOLDEN.json...]

holds the point clouds' golden files (default data/golden/cloud_*.json) instead, read
from their problem block alone, as another code would: every exact value (M in the
scaled graded basis, N_rho and diffuse per derivative exponent) must equal the
reference, and the reference's values written as a CSV must pass `enrich golden
compare` with every value compared.

Files of MPFR reference values (problem.reference: a window radial in r = sqrt(s),
such as Wendland's, whose values are irrational) are recomputed by the same code in
mpmath's interval arithmetic (mpmath.iv, every operation rounded outward) at
INTERVAL_BITS = 384 bits, the window written here from data/README.md's formula:
each reference value is then an interval [lo, hi] that holds the true value. The file
states a bound on its own error, |v - true| <= error (1 + |v|) (problem.reference.
error: 10^-48 for 50 significant digits). So the file's value v passes iff

    lo - error (1 + |v|) <= v <= hi + error (1 + |v|),

decided in Fractions. That is the whole tolerance: the file's stated error, and no
estimate of the reference's own error, since the enclosure is rigorous. It stays
tight because
  - every enclosure must be narrower than WIDTH_LIMIT (1 + |v|) = 10^-60 (1 + |v|),
    or the run fails. 384 bits carry 115 digits (2^-384 = 2.5*10^-116); interval
    Gauss-Jordan through the derivative recursion (global monomials, unscaled)
    widens the enclosures by up to 10^25 over that (the Hessians): the widest
    measured is 5*10^-92 (1 + |v|). At 256 bits the Hessians' reach 10^-53, over the
    limit: hence 384;
  - the stated error must be at most ERROR_LIMIT = 10^-40 and no smaller than the
    rounding to the stated digits (10^(1 - digits) / 2), or the run fails.
The file's values are measured within 5.0*10^-50 (1 + |v|) of the enclosures, their
rounding to 50 digits. A value moved by delta is caught once |delta| > (2 error +
WIDTH_LIMIT) (1 + |v|), about 2*10^-48 for |v| <= 1: a change in the 12th significant
digit (|delta| > 10^-12 |v|) of every value above 3*10^-36 (the smallest nonzero value
of the two files is 7*10^-17), a change of a 0 beyond 2*10^-48, and any change beyond
the 48th decimal of a value near 1. (`golden compare` of a CSV of doubles cannot see
such changes: its allowances are the double engine's.)

Every file named (or found) must be checked: a file this script cannot recompute (a
Gaussian window) fails the run, as does finding no file. The last line counts the
files, the values and the mismatches; the run exits 1 on any mismatch.
"""
import json
import os
import subprocess
import sys
import tomllib
from fractions import Fraction as F
from itertools import product

from generate import CUBIC, QUARTIC, WENDLAND, poly_derivative, power_window, spline

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# The MPFR reference files (see the docstring): the interval arithmetic's precision,
# the widest enclosure accepted and the loosest stated error accepted, both relative
# to 1 + |v|.
INTERVAL_BITS = 384
WIDTH_LIMIT = F(1, 10 ** 60)
ERROR_LIMIT = F(1, 10 ** 40)


# ---- Wendland's windows as data/README.md's Windows table writes them (Wendland 1995,
# unnormalised, as ArborX): psi_{3,1} = (1 - r)^4 (4r + 1), psi_{3,2} = (1 - r)^6 (35r^2 +
# 18r + 3), psi_{3,3} = (1 - r)^8 (32r^3 + 25r^2 + 8r + 1), as (l, factor lowest power first).
WENDLAND_FORMULA = {"wendland-c2": (4, [1, 4]), "wendland-c4": (6, [3, 18, 35]), "wendland-c6": (8, [1, 8, 25, 32])}


def expand_wendland(l, factor):
    """The coefficients in r (lowest first) of (1 - r)^l times the factor."""
    c = [F(1)]
    for _ in range(l):
        c = [a - b for a, b in zip(c + [F(0)], [F(0)] + c)]
    out = [F(0)] * (len(c) + len(factor) - 1)
    for i, a in enumerate(c):
        for k, b in enumerate(factor):
            out[i + k] += a * b
    return out


WENDLAND_PIECES = {name: [(F(1), expand_wendland(l, q))] for name, (l, q) in WENDLAND_FORMULA.items()}
# Two transcriptions of the documented formula, this one and the window reference's (generate.py,
# whose window_values.txt test_window holds the engine to), must agree.
for _name, _pieces in WENDLAND_PIECES.items():
    assert [(e, [F(a) for a in c]) for e, c in WENDLAND[_name]] == _pieces, _name


# ---- windows phi(r) as pieces (end, coefficients in r, lowest first): the textbook
# forms of the window reference (generate.py, which test_window holds the engine to)
def window_pieces(name, table):
    if name == "cubic-spline":
        return CUBIC
    if name == "quartic-spline":
        return QUARTIC
    if name in WENDLAND_PIECES:
        return WENDLAND_PIECES[name]
    if name == "power":
        a, b = (int(v) for v in table["window"]["exponents"])
        return power_window(a, b)
    return None  # piecewise and Gaussian: not handled here


def at(c, t):
    v = F(0)
    for a in reversed(c):
        v = v * t + F(a)
    return v


class Window:
    """w(z) and its z-derivatives (value, gradient, Hessian) in d dimensions."""

    def __init__(self, pieces, form, open_support):
        self.pieces, self.form, self.open = pieces, form, open_support
        if form == "radial":
            # phi(r) = psi(s), s = r^2: only even powers of r.
            self.squares = []
            for end, c in pieces:
                if any(F(c[n]) != 0 for n in range(1, len(c), 2)):
                    raise ValueError("radial window not a polynomial in r^2")
                self.squares.append((end * end, [F(a) for a in c[0::2]]))

    def inside(self, t):
        return t < 1 if self.open else t <= 1

    def phi1(self, z, k):
        """d^k phi(|z|)/dz^k for a 1D z."""
        return spline(self.pieces, z, k)[0] if self.inside(abs(z)) else F(0)

    def values(self, z):
        d = len(z)
        if self.form == "tensor":
            if not all(self.inside(abs(t)) for t in z):
                return None
            f = [[self.phi1(t, k) for k in range(3)] for t in z]

            def prod(orders):
                v = F(1)
                for i in range(d):
                    v *= f[i][orders[i]]
                return v
            g = [prod([1 if i == a else 0 for i in range(d)]) for a in range(d)]
            H = [[prod([(1 if i == a else 0) + (1 if i == b else 0) for i in range(d)]) for b in range(d)] for a in range(d)]
            return prod([0] * d), g, H
        s = sum(t * t for t in z)
        if not self.inside(s):
            return None
        for end, c in self.squares:
            if s <= end:
                break
        p0, p1, p2 = at(c, s), at(poly_derivative(c), s), at(poly_derivative(poly_derivative(c)), s)
        g = [2 * p1 * t for t in z]
        H = [[4 * p2 * z[a] * z[b] + (2 * p1 if a == b else 0) for b in range(d)] for a in range(d)]
        return p0, g, H


class RadialInR:
    """w(z) = phi(r), r = |z| = sqrt(s), s = z.z, for a window phi with odd powers of r
    (Wendland's), in the arithmetic `ar` (the intervals): s, the support test and the
    piece are decided exactly in Fractions, r = sqrt(s) is the one irrational step.
    In s, w = psi(s) with psi(s) = phi(sqrt s), so the gradient and Hessian are those of
    Window's radial branch, 2 psi' z and 4 psi'' z z^T + 2 psi' I, with

        psi'(s)  = phi'(r) / (2r)                = sum_i i c_i r^(i-2) / 2,
        psi''(s) = (phi''(r) - phi'(r)/r) / (4 r^2) = sum_i i (i-2) c_i r^(i-4) / 4.

    At s = 0 (a particle) they need c_1 = 0 (both Wendland pieces have it): then the
    gradient is 0 and the Hessian 2 psi'(0) I = 2 c_2 I, since psi'' = O(1/r) and
    z z^T = O(r^2)."""

    def __init__(self, pieces, open_support, ar):
        self.open, self.ar = open_support, ar
        self.pieces = []
        for end, c in pieces:
            c = [F(a) for a in c]
            d1 = [F(i * c[i], 2) for i in range(1, len(c))]                # times r^(i-2): r^-1 lowest
            d2 = [F(i * (i - 2) * c[i], 4) for i in range(1, len(c))]      # times r^(i-4): r^-3 lowest
            self.pieces.append((end * end, c, d1, d2))
        self.smooth_at_centre = len(pieces[0][1]) < 2 or F(pieces[0][1][1]) == 0

    def inside(self, s):
        return s < 1 if self.open else s <= 1

    def values(self, z):
        d, ar = len(z), self.ar
        s = sum(t * t for t in z)
        if not self.inside(s):
            return None
        for end2, c, d1, d2 in self.pieces:
            if s <= end2:
                break
        lift = ar.lift
        if s == 0:
            if not self.smooth_at_centre:
                sys.exit("clouds.py: a radial window with a linear term in r has no derivatives at its centre")
            p1 = lift(c[2]) if len(c) > 2 else lift(F(0))
            zero = lift(F(0))
            return lift(c[0]), [zero] * d, [[2 * p1 if a == b else zero for b in range(d)] for a in range(d)]
        r = ar.sqrt(lift(s))
        phi = ar.horner(c, r)
        p1 = ar.horner(d1, r) / r                  # psi'(s)
        p2 = ar.horner(d2, r) / (r * r * r)        # psi''(s)
        zl = [lift(t) for t in z]
        g = [2 * p1 * t for t in zl]
        H = [[4 * p2 * zl[a] * zl[b] + (2 * p1 if a == b else 0) for b in range(d)] for a in range(d)]
        return phi, g, H


# ---- the two arithmetics: Fractions (exact) and mpmath intervals (enclosures) ----
class Rationals:
    exact = True

    @staticmethod
    def lift(q):
        return q

    @staticmethod
    def is_zero(v):
        return v == 0

    @staticmethod
    def solve(A, b):
        return solve(A, b)

    @staticmethod
    def bounds(v):
        return v, v


class Intervals:
    """mpmath's interval context (mpmath.iv) at `bits` bits: every operation rounds
    outward, so every number is an interval that holds the exact value of the same
    formula; a rational input is lifted as the enclosure of numerator / denominator."""
    exact = False

    def __init__(self, bits):
        from mpmath import iv, libmp  # Debian's python3-mpmath
        iv.prec = bits
        self.iv, self.libmp, self.bits = iv, libmp, bits

    def lift(self, q):
        return self.iv.mpf(q.numerator) / self.iv.mpf(q.denominator)

    @staticmethod
    def is_zero(v):
        return False  # an interval adds even when it holds 0 (skipping is an exact-only shortcut)

    def sqrt(self, v):
        return self.iv.sqrt(v)

    def horner(self, c, t):
        """sum_i c_i t^i for Fractions c_i."""
        v = self.lift(F(0))
        for a in reversed(c):
            v = v * t + self.lift(a)
        return v

    def bounds(self, v):
        """The interval's ends as exact Fractions."""
        lo, hi = v._mpi_
        return F(*self.libmp.to_rational(lo)), F(*self.libmp.to_rational(hi))

    def solve(self, A, b):
        """Gauss-Jordan with the pivot of largest magnitude in intervals; None (singular or
        undecided) when every candidate pivot holds 0."""
        def largest(M, col):
            piv, best = None, None
            for r in range(col, len(M)):
                low = abs(M[r][col]).a  # the smallest magnitude in the interval
                if low > 0 and (best is None or low > best):
                    piv, best = r, low
            return piv
        return gauss_jordan(A, b, largest)


EXACT = Rationals()


# ---- exact linear algebra ----------------------------------------------------
def gauss_jordan(A, b, pivot):
    """A x = b by Gauss-Jordan, pivot(M, col) choosing the pivot row (None: singular)."""
    n = len(A)
    M = [row[:] + [b[i]] for i, row in enumerate(A)]
    for col in range(n):
        piv = pivot(M, col)
        if piv is None:
            return None
        M[col], M[piv] = M[piv], M[col]
        inv = 1 / M[col][col]
        M[col] = [v * inv for v in M[col]]
        for r in range(n):
            if r != col:
                f = M[r][col]
                M[r] = [a - f * c for a, c in zip(M[r], M[col])]
    return [M[i][n] for i in range(n)]


def solve(A, b):
    """A x = b by Gauss-Jordan in Fractions; None if A is singular."""
    return gauss_jordan(A, b, lambda M, col: next((r for r in range(col, len(M)) if M[r][col] != 0), None))


def exponents(d, m):
    return [e for e in product(range(m + 1), repeat=d) if sum(e) <= m]


def mono(e, x, order):
    """d^order x^e (order a tuple of derivative counts)."""
    v = F(1)
    for ei, xi, oi in zip(e, x, order):
        if oi > ei:
            return F(0)
        for t in range(oi):
            v *= ei - t
        v *= xi ** (ei - oi)
    return v


def matvec(A, v):
    return [sum(a * b for a, b in zip(row, v)) for row in A]


def reference_point(scene, x, K, ar=EXACT):
    """The values at x in the arithmetic `ar`: Fractions, or intervals (a window radial
    in r). Positions, z and the support test stay exact; only the window's values and
    what is computed from them are in `ar`."""
    d, m, rho, W, P = scene["d"], scene["m"], scene["rho"], scene["window"], scene["particles"]
    lift, solve = ar.lift, ar.solve
    E = exponents(d, m)
    L = len(E)
    unit = [tuple(1 if i == a else 0 for i in range(d)) for a in range(d)]
    pair = {(a, b): tuple(unit[a][i] + unit[b][i] for i in range(d)) for a in range(d) for b in range(d)}
    near = []
    for j, xj in enumerate(P):
        z = [(xi - xji) / rho for xi, xji in zip(x, xj)]
        wv = W.values(z)
        if wv is not None:
            w, g, H = wv
            # y-derivatives of w((y - x_j)/rho): 1/rho per order.
            near.append((j, [lift(mono(e, xj, (0,) * d)) for e in E], w, [t / lift(rho) for t in g],
                         [[t / lift(rho * rho) for t in r] for r in H]))
    zero = [[lift(F(0))] * L for _ in range(L)]

    def gram(weight):
        A = [row[:] for row in zero]
        for j, pj, w, g, H in near:
            c = weight(w, g, H)
            if not ar.is_zero(c):
                for a in range(L):
                    for b in range(L):
                        A[a][b] += c * pj[a] * pj[b]
        return A
    A = gram(lambda w, g, H: w)
    p = [lift(mono(e, x, (0,) * d)) for e in E]
    v = solve(A, p)
    if v is None:
        return {"singular": True, "neighbours": [j for j, *_ in near]}
    dA = [gram(lambda w, g, H, a=a: g[a]) for a in range(d)] if K >= 1 else []
    dp = [[lift(mono(e, x, unit[a])) for e in E] for a in range(d)]
    dv = []
    if K >= 1:
        for a in range(d):
            r = [dp[a][i] - t for i, t in enumerate(matvec(dA[a], v))]
            dv.append(solve(A, r))
    ddv = {}
    if K >= 2:
        for a in range(d):
            for b in range(a, d):
                ddA = gram(lambda w, g, H, a=a, b=b: H[a][b])
                q = [lift(mono(e, x, pair[(a, b)])) for e in E]
                r = [q[i] - s1 - s2 - s3 for i, (s1, s2, s3) in
                     enumerate(zip(matvec(dA[a], dv[b]), matvec(dA[b], dv[a]), matvec(ddA, v)))]
                ddv[(a, b)] = solve(A, r)

    def dot(u, w):
        return sum(s * t for s, t in zip(u, w))
    # GMLS: c_j = w_j p_j^T A^-1 D p(x), the orders <= min(K, m); A^-1 D p(x) once per point.
    gmls1 = [solve(A, dp[a]) for a in range(d)] if min(K, m) >= 1 else []
    gmls2 = ([[solve(A, [lift(mono(e, x, pair[(a, b)])) for e in E]) for b in range(d)] for a in range(d)]
             if min(K, m) >= 2 else [])
    out = {"singular": False, "particles": {}}
    for j, pj, w, g, H in near:
        vals = {"N": w * dot(pj, v)}
        if K >= 1:
            vals["gradient"] = [g[a] * dot(pj, v) + w * dot(pj, dv[a]) for a in range(d)]
        if K >= 2:
            hess = [[None] * d for _ in range(d)]
            for a in range(d):
                for b in range(d):
                    lo, hi = min(a, b), max(a, b)
                    hess[a][b] = (H[a][b] * dot(pj, v) + g[a] * dot(pj, dv[b]) + g[b] * dot(pj, dv[a]) +
                                  w * dot(pj, ddv[(lo, hi)]))
            vals["hessian"] = hess
        diffuse = {"N": vals["N"]}
        if min(K, m) >= 1:
            diffuse["gradient"] = [w * dot(pj, gmls1[a]) for a in range(d)]
        if min(K, m) >= 2:
            diffuse["hessian"] = [[w * dot(pj, gmls2[a][b]) for b in range(d)] for a in range(d)]
        vals["diffuse"] = diffuse
        out["particles"][j] = vals
    return out


# ---- the scene -----------------------------------------------------------------
def number(v):
    return F(str(v)) if not isinstance(v, str) else F(v)


def read_scene(path):
    with open(path, "rb") as f:
        t = tomllib.load(f)
    c = t["cloud"]
    d = int(c["dimension"])
    if "positions" in c:
        particles = [tuple(number(v) for v in p) for p in c["positions"]]
    else:
        particles = []
        with open(os.path.join(os.path.dirname(path), c["positions_csv"])) as f:
            for line in f:
                line = line.strip()
                if line and not line.startswith("#"):
                    particles.append(tuple(F(v.strip()) for v in line.split(",")))
    pieces = window_pieces(c["window"], t)
    if pieces is None:
        return None
    open_support = t.get("window", {}).get("support", "closed") == "open"
    form = c.get("form", "radial")
    try:
        W = Window(pieces, form, open_support)
    except ValueError:
        return None
    sample = t.get("sample", {})
    points = [tuple(number(v) for v in p) for p in sample.get("points", [])]
    if "grid" in sample:
        g = sample["grid"]
        lo, hi, n = [number(v) for v in g["lower"]], [number(v) for v in g["upper"]], [int(v) for v in g["counts"]]
        axes = [[lo[i] if n[i] == 1 else lo[i] + (hi[i] - lo[i]) * F(k, n[i] - 1) for k in range(n[i])] for i in range(d)]
        points += [tuple(p) for p in product(*axes)]
    return {"d": d, "m": int(t["enrichment"]["consistency"]), "rho": number(c["dilation"]), "window": W,
            "particles": particles, "points": points, "K": int(sample.get("derivatives", 0))}


# ---- the golden files ------------------------------------------------------------
def graded(d, m):
    """The golden files' basis order: degree, then a_1 descending, then a_2, ..."""
    return sorted(exponents(d, m), key=lambda e: (sum(e),) + tuple(-a for a in e))


def golden_window(problem):
    """The window of a problem block and its arithmetic: Fractions for a window rational
    at rational points, intervals for a radial one with odd powers of r (Wendland's);
    (None, None) for a window not written here (the Gaussian)."""
    name = problem["window"]
    if name.startswith("power("):
        a, b = (int(v) for v in name[len("power("):-1].split(","))
        pieces = power_window(a, b)
    else:
        pieces = window_pieces(name, {})
    if pieces is None:
        return None, None
    open_support = problem["support"] == "open"
    try:
        return Window(pieces, problem["form"], open_support), EXACT
    except ValueError:  # radial in r: irrational values
        ar = Intervals(INTERVAL_BITS)
        return RadialInR(pieces, open_support, ar), ar


def decimal(q, digits=20):
    """A Fraction as a short decimal, for messages."""
    from mpmath import mp, mpf
    with mp.workdps(digits + 5):
        return mp.nstr(mpf(q.numerator) / q.denominator, digits)


MISMATCHES_SHOWN = 10


def golden_reference(path, enrich):
    """Checks one golden file; returns its figures, or None when it cannot be checked here."""
    with open(path) as f:
        doc = json.load(f)
    pb = doc["problem"]
    name = os.path.relpath(path, ROOT) if os.path.abspath(path).startswith(ROOT + os.sep) else path
    W, ar = golden_window(pb)
    if W is None:
        return None
    reference = pb.get("reference")
    if reference is None and not ar.exact:
        sys.exit("%s: a window radial in r has no exact values, but the file has no reference block" % name)
    if reference is not None:
        # The file's own error bound is the tolerance (see the docstring); it must be
        # consistent with its digits (no tighter than their rounding) and tight.
        ref_error, digits = F(reference["error"]), int(reference["digits"])
        if not F(1, 2 * 10 ** (digits - 1)) <= ref_error <= ERROR_LIMIT:
            sys.exit("%s: reference error %s is not between the rounding to %d digits and %s" % (
                name, reference["error"], digits, decimal(ERROR_LIMIT, 3)))
    d, m, K, rho = pb["dimension"], pb["m"], pb["derivatives"], F(pb["rho"])
    particles = [tuple(F(v) for v in p) for p in pb["particles"]]
    scene = {"d": d, "m": m, "rho": rho, "window": W, "particles": particles}
    E = graded(d, m)
    rows, count, mismatches = [], 0, []
    worst_dev = worst_width = F(0)
    for point in doc["points"]:
        x = tuple(F(v) for v in point["x"])
        where = "%s at x = %s" % (name, ";".join(point["x"]))
        ref = reference_point(scene, x, K, ar)
        if ref["singular"]:
            sys.exit("%s: singular here%s, but the golden file has values" % (
                where, "" if ar.exact else " (or no pivot decided at %d bits)" % ar.bits))
        mine = {}
        zero = ar.lift(F(0))
        G = [[zero] * len(E) for _ in E]
        for j, xj in enumerate(particles):
            z = [(xi - xji) / rho for xi, xji in zip(x, xj)]
            wv = W.values(z)
            if wv is not None:
                p = [ar.lift(mono(e, z, (0,) * d)) for e in E]
                for a in range(len(E)):
                    for b in range(len(E)):
                        G[a][b] += wv[0] * p[a] * p[b]
        for a in range(len(E)):
            for b in range(a, len(E)):
                mine[("M", (a, b))] = G[a][b]
        for j, vals in ref["particles"].items():
            for source, q in ((vals, "N_rho"), (vals["diffuse"], "diffuse")):
                if q == "diffuse" and not pb["diffuse"]:
                    continue
                for e in product(range(3), repeat=d):
                    order = sum(e)
                    if order > (K if q == "N_rho" else min(K, m)):
                        continue
                    idx = [i for i in range(d) for _ in range(e[i])]
                    v = (source["N"] if order == 0 else source["gradient"][idx[0]] if order == 1
                         else source["hessian"][idx[0]][idx[1]])
                    mine[(q, (j,) + e)] = v
        got = {(v["quantity"], tuple(v["indices"])): F(v["exact"]) for v in point["values"]}
        if set(got) != set(mine):
            sys.exit("%s: the golden file has %d values, the reference %d (only in the file: %s; only here: %s)" % (
                where, len(got), len(mine), sorted(set(got) - set(mine))[:3], sorted(set(mine) - set(got))[:3]))
        for key, v in got.items():
            what = "%s: %s %s" % (where, key[0], ";".join(str(i) for i in key[1]))
            if reference is None:
                if v != mine[key]:
                    mismatches.append("%s: golden %s, reference %s" % (what, v, mine[key]))
                double = float(mine[key])
            else:
                # v passes iff the file's stated error reaches the enclosure [lo, hi] of the true value.
                lo, hi = ar.bounds(mine[key])
                scale = 1 + abs(v)
                tol = ref_error * scale
                if hi - lo > WIDTH_LIMIT * scale:
                    sys.exit("%s: the reference's enclosure is %s wide at %d bits, over %s (1 + |v|): raise "
                             "INTERVAL_BITS" % (what, decimal(hi - lo, 3), ar.bits, decimal(WIDTH_LIMIT, 3)))
                mid = (lo + hi) / 2
                worst_dev = max(worst_dev, abs(v - mid) / scale)
                worst_width = max(worst_width, (hi - lo) / scale)
                if not lo - tol <= v <= hi + tol:
                    mismatches.append("%s: golden %s, reference %s (|difference| / (1 + |v|) = %s, over the "
                                      "file's error %s)" % (what, decimal(v, digits + 5), decimal(mid, digits + 5),
                                                            decimal(abs(v - mid) / scale, 3), decimal(ref_error, 3)))
                double = float(mid)  # correctly rounded (Fraction to float)
            rows.append("%s,%s,%s,%s,,%r\n" % (doc["name"], ";".join(point["x"]), key[0],
                                               ";".join(str(i) for i in key[1]), double))
        count += len(got)
    # The reference's values through `golden compare`, as another code's.
    csv = os.path.join(os.environ.get("TMPDIR", "/tmp"), "clouds_reference_%d.csv" % os.getpid())
    with open(csv, "w") as f:
        f.write("scene,x,quantity,indices,exact,double\n" + "".join(rows))
    run = subprocess.run([enrich, "golden", "compare", path, csv], capture_output=True, text=True, cwd=ROOT)
    os.remove(csv)
    compare = None
    if run.returncode != 0 or ("%d values compared, 0 over their allowance" % count) not in run.stdout:
        compare = "%s: golden compare of the reference's CSV: exit %d\n%s" % (
            name, run.returncode, (run.stdout[-2000:] + run.stderr[-2000:]).strip())
    if count == 0:
        mismatches.append("%s: no value in the file" % name)
    return {"values": count, "mismatches": mismatches, "compare": compare, "reference": reference is not None,
            "deviation": worst_dev, "width": worst_width,
            "error": ref_error if reference is not None else None}


def main_golden(paths, enrich):
    paths = paths or sorted(os.path.join(ROOT, "data/golden", f)
                            for f in os.listdir(os.path.join(ROOT, "data/golden"))
                            if f.startswith("cloud_") and f.endswith(".json"))
    files = values = exact = 0
    skipped, mismatches, compare_failed = [], [], []
    for path in paths:
        r = golden_reference(path, enrich)
        base = os.path.basename(path)
        if r is None:
            skipped.append(base)
            print("  %s: NOT CHECKED (a window this script does not compute)" % base)
            continue
        files += 1
        values += r["values"]
        mismatches += r["mismatches"]
        if r["compare"]:
            compare_failed.append(r["compare"])
        if r["reference"]:
            print("  %s: %d MPFR reference values against %d-bit interval enclosures: %d mismatches (outside by "
                  "more than the file's error %s (1 + |v|)); largest |v - reference| / (1 + |v|) = %s, widest "
                  "enclosure %s (1 + |v|); golden compare %s" % (
                      base, r["values"], INTERVAL_BITS, len(r["mismatches"]), decimal(r["error"], 3),
                      decimal(r["deviation"], 3), decimal(r["width"], 3), "FAILED" if r["compare"] else "passed"))
        else:
            exact += 1
            print("  %s: %d exact values: %d mismatches (not equal to the reference); golden compare %s" % (
                base, r["values"], len(r["mismatches"]), "FAILED" if r["compare"] else "passed"))
    for line in mismatches[:MISMATCHES_SHOWN]:
        print("MISMATCH " + line)
    for line in compare_failed:
        print("COMPARE " + line)
    print("clouds.py --golden: %d golden files checked (%d exact, %d MPFR reference), %d values, %d mismatches; "
          "golden compare passed the reference's CSV of %d of %d files; %d files not checked%s"
          % (files, exact, files - exact, values, len(mismatches), files - len(compare_failed), files, len(skipped),
             (" (" + ", ".join(skipped) + ")") if skipped else ""))
    if files == 0:
        sys.exit("clouds.py --golden: FAIL: no golden file checked")
    if skipped or mismatches or compare_failed:
        sys.exit("clouds.py --golden: FAIL: %d file(s) not checked, %d mismatch(es), %d golden compare failure(s)"
                 % (len(skipped), len(mismatches), len(compare_failed)))


def main():
    enrich = os.environ.get("ENRICH", os.path.join(ROOT, "build/bin/enrich"))
    if sys.argv[1:2] == ["--golden"]:
        return main_golden(sys.argv[2:], enrich)
    paths = sys.argv[1:] or sorted(os.path.join(ROOT, "data/scenes/cloud", f)
                                   for f in os.listdir(os.path.join(ROOT, "data/scenes/cloud")) if f.endswith(".toml"))
    values = scenes = singular = 0
    for path in paths:
        scene = read_scene(path)
        if scene is None:
            continue  # a window that is not rational: no exact engine
        scenes += 1
        K = scene["K"]
        got = json.loads(subprocess.run([enrich, "eval", path, "--engine", "exact", "--diffuse", "0"],
                                        check=True, capture_output=True, text=True).stdout)
        if len(got["points"]) != len(scene["points"]):
            sys.exit("%s: %d points printed, %d in the scene" % (path, len(got["points"]), len(scene["points"])))
        for x, point in zip(scene["points"], got["points"]):
            where = "%s at %s" % (os.path.relpath(path, ROOT), point["text"])
            ref = reference_point(scene, x, K)
            if ref["singular"] != ("singular" in point):
                sys.exit("%s: singular here %s, in enrich %s" % (where, ref["singular"], "singular" in point))
            if ref["singular"]:
                singular += 1
                continue
            idx = [p["index"] for p in point["particles"]]
            if idx != sorted(ref["particles"]):
                sys.exit("%s: particles %s here, %s in enrich" % (where, sorted(ref["particles"]), idx))
            for p in point["particles"]:
                r = ref["particles"][p["index"]]
                for key in ("N", "gradient", "hessian"):
                    for source, mine in ((p, r), (p.get("diffuse", {}), r["diffuse"])):
                        if key not in mine:
                            continue
                        a = json.dumps(source.get(key))
                        b = json.dumps(mine[key], default=str)
                        if a != b:
                            sys.exit("%s: particle %d %s: enrich %s, reference %s" % (where, p["index"], key, a[:200], b[:200]))
                        values += 1
    if scenes == 0:
        sys.exit("clouds.py: no scene with a rational window: nothing checked")
    print("clouds.py: %d scenes, %d value lists equal to the independent computation, %d singular points agreed"
          % (scenes, values, singular))


if __name__ == "__main__":
    main()
