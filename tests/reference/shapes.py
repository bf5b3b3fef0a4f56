#!/usr/bin/env python3
"""Exact reference values of the enriched (and plain MLS) shape functions, computed
outside the engine: a second implementation that shares no code with lib/.

For every shipped scene (data/scenes/*.toml, data/scenes/golden/*.toml,
data/scenes/stiff/*.toml) this program reads the TOML itself (tomllib, every
float taken from its literal text with Fraction) and computes, in exact
rationals (fractions.Fraction), at the scene's points:

  * the FE Lagrange values N_i^h and their derivatives (2.2), from the product
    form prod_{m != l} (x - xi_m)/(xi_l - xi_m) of the element of x;
  * the Gram matrix M(x) = sum_j P(z_j) P(z_j)^T phi(z_j) (2.8), z_j = (x - x_j)/rho;
  * T(x) = P(0) - sum_i P((x - x_i)/rho) N_i^h(x) (2.7), T = P(0) in MLS mode;
  * alpha(x) from M alpha = T (2.7), N_j^rho = P(z_j)^T alpha phi(z_j) (2.4)
    for every j with |x - x_j| <= rho;
  * the Lemma 3.3 sums S_{r,k} = sum_i (x - x_i)^r d^k N_i^h/dx^k, r = 0..m+1;
  * a per-target support (GMLS codes): at each x the one dilation
    eps(x) = c d_k(x), the k-th smallest distance from x to a particle times c;
    the windows phi((x - x_j)/eps(x)) carry its slope from the right into the
    derivatives (the basis stays scaled by eps(x0));
  * in MLS mode, the diffuse (GMLS) operator coefficients c_j^(k), k = 0..m: the
    k-th derivative at x of the weighted least-squares fit of the data e_j, in
    the unscaled monomials y^a (G b = V^T Phi e_j, c_j^(k) = sum_a b_a (a)_k x^(a-k));
  * ||M||_inf, ||M^-1||_inf (M^-1 by Gauss-Jordan) and kappa_inf = ||M|| ||M^-1||,
    and the exact rank of M where it is singular.

Derivatives do not come from Leibniz sums or from the recursion of Lemma 3.6:
every quantity is a truncated Taylor series ("jet") in t = x - x0 of order K,
and the jets are carried through the products, the window polynomial (Horner
on the piece of r = |z| that holds x0; the splines are C^2 and K <= 2, so the
piece chosen at a breakpoint does not matter) and through plain Gaussian
elimination on jets (division of jets by the inverse power series). The
windows are their textbook piecewise polynomials in r = |z| (as generate.py):
cubic 2/3 - 4r^2 + 4r^3 (r <= 1/2), 4/3 - 4r + 4r^2 - (4/3)r^3 (1/2 < r <= 1);
quartic 1 - 6r^2 + 8r^3 - 3r^4; Wendland's psi_{3,k} multiplied out from
(1 - r)^l times their factor, (1 - r^a)^b by the binomial theorem, a
piecewise window as the scene writes it. The Gaussian windows (exp(-a z^2),
shifted or cut, K = 0) are computed with decimal at 80 digits and used only
for the floating comparison (the exact engine refuses them).

Each point also gets a first-order forward-error scale s for double (the
"Error scale" block of evaluate()): a componentwise (Skeel-type) bound of the
effect of relative perturbations of size 1 (times eps) on every rounded input
(|x| + |x_j| instead of |x - x_j| where an input is not a double), every term
of T and M, and the last products, carried through the same jets with
absolute values and |M^-1| as a jet (its Taylor coefficients W_n from the
exact M(x0)^-1, in 80-digit decimal). check_shapes.py holds the double engine
to |double - exact| <= C eps s. The scale is a sensitivity of the problem, not
of the tool's algorithm; where the tool widens precision (ill-conditioned
M(x)) its error is far below it.

Points: the scene's sample points (sample.points and sample.per_element,
merged, sorted, deduplicated); a scene without sample points (the stiff ones)
gets the audit's points at 4 samples per element (domain ends, FE nodes,
x_e + i h_e/4, support edges x_j +- rho and window breaks x_j +- rho/2, inside
[a, b]). If that gives more than max_eval_points(m) points (40 for m <= 4,
16 for m <= 7, 10 beyond: the values' digits grow with m, and each file stays
under 300 KB and the whole generation under ~20 s), every s-th point is kept
(s the smallest stride that fits) and b. Eval points
use the largest derivative order the scene allows: min(p, 2) (2 in MLS mode)
and at most the window's smoothness C^s (computed from its pieces), 0 for the
Gaussian. The audit points (same rule, all of them,
plus the scene's sample points) get M's norms, rank and kappa only.

Python standard library only. Regenerate with

    python3 tests/reference/shapes.py tests/reference/shapes

which writes one JSON per scene, byte for byte deterministic
(`--check DIR` compares instead of writing and exits 1 on a difference).
"""
import hashlib
import json
import os
import sys
import tomllib
from decimal import Decimal, getcontext
from fractions import Fraction as F
from math import comb, factorial

getcontext().prec = 80
FORMAT = "enrich-reference-shapes-1"
ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCENE_GLOBS = ["data/scenes", "data/scenes/golden", "data/scenes/stiff"]


def max_eval_points(m):
    """The cap on eval points: the values grow with m (file size and time)."""
    return 40 if m <= 4 else 16 if m <= 7 else 10
AUDIT_SAMPLES = 4

CUBIC = [(F(1, 2), [F(2, 3), F(0), F(-4), F(4)]),
         (F(1), [F(4, 3), F(-4), F(4), F(-4, 3)])]
QUARTIC = [(F(1), [F(1), F(0), F(-6), F(8), F(-3)])]


def poly_mul(a, b):
    out = [F(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += F(x) * F(y)
    return out


def one_minus_r_times(power, factor):
    """(1 - r)^power * factor(r), coefficients in r."""
    out = [F(1)]
    for _ in range(power):
        out = poly_mul(out, [1, -1])
    return poly_mul(out, factor)


def window_name(parts, table):
    """The name `enrich` reports: the parameters of power and piecewise
    written out (rationals as n/d, pieces as end:coefficients joined by ;)."""
    name = parts["window"]
    if name == "power":
        return "power({},{})".format(*(int(v) for v in table["exponents"]))
    if name == "piecewise":
        def text(q):
            q = num(q)
            return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"
        return "piecewise(" + ";".join(text(e) + ":" + ",".join(text(v) for v in cs)
                                       for e, cs in zip(table["ends"], table["pieces"])) + ")"
    if name == "gaussian" and any(k in table for k in ("shape", "decay", "shifted")):
        def text(q):
            q = num(q)
            return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"
        given = "decay=" + text(table["decay"]) if "decay" in table else "shape=" + text(table.get("shape", "2/5"))
        if given == "shape=2/5" and table.get("shifted", True):
            return "gaussian"
        return f"gaussian({given},{'shifted' if table.get('shifted', True) else 'cut'})"
    return name


def gaussian_parameters(table):
    """(a, shifted, open edge) of exp(-a z^2): a = 1/c^2 from the shape c
    (default 2/5) or the decay a as given."""
    a = num(table["decay"]) if "decay" in table else 1 / num(table.get("shape", "2/5")) ** 2
    return a, bool(table.get("shifted", True)), table.get("support", "closed") == "open"


def window_pieces(parts, table):
    """The scene's polynomial window as pieces (r_hi, coefficients in r):
    Wendland's psi_{3,k} from their factored forms, (1 - r^a)^b by the binomial
    theorem, a piecewise window as written; None for the Gaussian."""
    name = parts["window"]
    if name == "cubic-spline":
        return CUBIC
    if name == "quartic-spline":
        return QUARTIC
    if name == "wendland-c2":
        return [(F(1), one_minus_r_times(4, [1, 4]))]
    if name == "wendland-c4":
        return [(F(1), one_minus_r_times(6, [3, 18, 35]))]
    if name == "wendland-c6":
        return [(F(1), one_minus_r_times(8, [1, 8, 25, 32]))]
    if name == "power":
        a, b = (int(v) for v in table["exponents"])
        c = [F(0)] * (a * b + 1)
        for i in range(b + 1):
            c[a * i] += F(comb(b, i) * (-1) ** i)
        return [(F(1), c)]
    if name == "piecewise":
        return [(num(e), [num(v) for v in cs]) for e, cs in zip(table["ends"], table["pieces"])]
    return None


# ----------------------------------------------------------------------------- scenes

class Skip(Exception):
    """A scene this reference cannot (or must not) evaluate, with the reason."""


def num(v):
    """A scene number: int, float (its literal text, see parse_float) or string."""
    if isinstance(v, bool):
        raise ValueError(v)
    if isinstance(v, (int, F)):
        return F(v)
    if isinstance(v, str):
        return F(v.strip())
    raise ValueError(v)


def read_scene(path):
    with open(path, "rb") as f:
        raw = f.read()
    d = tomllib.loads(raw.decode("utf-8"), parse_float=F)
    mesh, parts, enr, sample = d["mesh"], d["particles"], d["enrichment"], d.get("sample", {})
    mode = enr.get("mode", "enriched")
    p = int(mesh.get("order", 1))
    if "nodes" in mesh:
        vertices = [num(v) for v in mesh["nodes"]]
    else:
        a, b = (num(v) for v in mesh["domain"])
        n = int(mesh["elements"])
        vertices = [a + (b - a) * F(i, n) for i in range(n + 1)]
    a, b = vertices[0], vertices[-1]
    if "positions" in parts:
        particles = [num(v) for v in parts["positions"]]
    else:
        dsp = num(parts["spacing"])
        count = (b - a) / dsp
        assert count.denominator == 1
        particles = [a + i * dsp for i in range(int(count) + 1)]
    # Per-particle dilations: a list, or rho_j = factor x the distance from x_j
    # to its k-th nearest other particle (all distances sorted: O(n^2), plain).
    if "dilations" in parts:
        rhos = [num(v) for v in parts["dilations"]]
    elif "dilation_factor" in parts:
        c, k = num(parts["dilation_factor"]), int(parts["dilation_neighbour"])
        rhos = [c * sorted(abs(xi - xj) for i, xi in enumerate(particles) if i != j)[k - 1]
                for j, xj in enumerate(particles)]
    else:
        rhos = None
    # A per-target support: at x0 the one dilation eps(x0) = c d_k(x0) (evaluate()).
    target = (num(parts["target_factor"]), int(parts["target_neighbour"])) if "target_factor" in parts else None
    if target:
        rho = None
    else:
        rho = max(rhos) if rhos else num(parts["dilation"])  # the basis scale and the widest support
    points = set(num(v) for v in sample.get("points", []))
    n = int(sample.get("per_element", 0))
    if n > 0:
        for e in range(len(vertices) - 1):
            h = vertices[e + 1] - vertices[e]
            points.update(vertices[e] + h * F(i, n) for i in range(n))
        points.add(b)
    return {"raw": raw, "mode": mode, "p": p, "m": int(enr["consistency"]), "vertices": vertices,
            "a": a, "b": b, "rho": rho, "particles": particles, "window": parts["window"],
            "rhos": rhos or [rho] * len(particles), "per_particle": rhos is not None, "target": target,
            "pieces": window_pieces(parts, d.get("window", {})),
            "gaussian": gaussian_parameters(d.get("window", {})),
            "window_name": window_name(parts, d.get("window", {})),
            "points": sorted(points), "K_scene": int(sample.get("derivatives", 0))}


# ----------------------------------------------------------------------------- jets
# A jet is a list of K + 1 Taylor coefficients in t = x - x0.

def jconst(c, K):
    return [c] + [c * 0] * K


def jadd(u, v):
    return [a + b for a, b in zip(u, v)]


def jsub(u, v):
    return [a - b for a, b in zip(u, v)]


def jscale(u, c):
    return [a * c for a in u]


def jmul(u, v):
    K = len(u) - 1
    return [sum((u[i] * v[n - i] for i in range(n + 1)), u[0] * 0) for n in range(K + 1)]


def jinv(u):
    """1/u for u[0] != 0: w with u w = 1, solved coefficient by coefficient."""
    K = len(u) - 1
    w = [1 / u[0]]
    for n in range(1, K + 1):
        w.append(-sum((u[i] * w[n - i] for i in range(1, n + 1)), u[0] * 0) / u[0])
    return w


def jabs(u):
    return [abs(a) for a in u]


def jpoly(coeffs, r):
    """sum c_i r^i by Horner in jet arithmetic."""
    K = len(r) - 1
    out = jconst(coeffs[-1] * 1, K)
    for c in reversed(coeffs[:-1]):
        out = jadd(jmul(out, r), jconst(c, K))
    return out


def jpow(u, n):
    out = jconst(u[0] * 0 + 1, len(u) - 1)
    for _ in range(n):
        out = jmul(out, u)
    return out


def ipow(v, n):
    """v^n by repeated products (Decimal refuses 0 ** 0)."""
    out = v * 0 + 1
    for _ in range(n):
        out = out * v
    return out


def deriv(jet, k):
    return jet[k] * factorial(k)


# ----------------------------------------------------------------------------- windows

def poly_derivative_at(c, d, r):
    """The d-th derivative at r of sum_i c_i r^i."""
    return sum(F(factorial(i), factorial(i - d)) * F(ci) * r ** (i - d) for i, ci in enumerate(c) if i >= d)


def smoothness(pieces, top=2):
    """The largest s <= top with the window C^s on R, from its pieces in r = |z|:
    the odd terms at r = 0, the derivatives' jumps at every join, and the zero
    function past r = 1."""
    s = top
    c0 = pieces[0][1]
    odd = [i for i, ci in enumerate(c0) if i % 2 == 1 and F(ci) != 0]
    if odd:
        s = min(s, odd[0] - 1)
    for (end, c), (_, nxt) in zip(pieces, pieces[1:]):
        jump = [d for d in range(top + 1) if poly_derivative_at(c, d, end) != poly_derivative_at(nxt, d, end)]
        if jump:
            s = min(s, jump[0] - 1)
    edge = [d for d in range(top + 1) if poly_derivative_at(pieces[-1][1], d, F(1)) != 0]
    if edge:
        s = min(s, edge[0] - 1)
    return s


def window_jet(sc, z, K, zabs=None):
    """phi(z(t)) for the jet z(t) = z0 + t/rho, and (floats) the jet of the
    majorant polynomial sum |c_i| r^i at the majorant jet zabs of |z| (the
    condition scale of its evaluation)."""
    z0 = z[0]
    zero = z0 * 0
    if sc["pieces"] is None:  # a Gaussian exp(-a z^2), shifted to 0 at |z| = 1 or cut there
        assert K == 0
        a, shifted, open_edge = sc["gaussian"]
        if abs(z0) > 1 or (abs(z0) == 1 and open_edge):
            return [zero], [0.0]
        if abs(z0) == 1 and shifted:  # phi = 0 exactly; the scale of its evaluation is not
            z0 = zero + 1
        a = Decimal(a.numerator) / Decimal(a.denominator)
        u = a * z0 ** 2
        if not shifted:
            return [(-u).exp()], [float((-u).exp() * (1 + u))]
        tail = (-a).exp()
        return [((-u).exp() - tail) / (1 - tail)], [float(((-u).exp() * (1 + u) + tail) / (1 - tail))]
    pieces = sc["pieces"]
    r0 = abs(z0)
    if r0 > 1:
        return jconst(zero, K), jconst(0.0, K)
    r = z if z0 >= 0 else jscale(z, -1)
    for hi, c in pieces:
        if r0 <= hi:
            break
    scale = jpoly([float(abs(ci)) for ci in c], zabs)
    if r0 == 1:  # the support edge: phi and its derivatives to K vanish (K <= the window's smoothness)
        assert all(poly_derivative_at(c, d, F(1)) == 0 for d in range(K + 1)), "window without a zero of order K + 1 at its edge"
        return jconst(zero, K), scale
    return jpoly(c, r), scale


# ----------------------------------------------------------------------------- linear algebra

def solve_jets(M, rhs):
    """Gaussian elimination with row exchanges on a matrix of jets; rhs is a
    list of right-hand sides (lists of jets). The pivot is the first row whose
    constant term has the largest magnitude. Returns the solutions."""
    n = len(M)
    A = [[list(M[i][j]) for j in range(n)] + [list(b[i]) for b in rhs] for i in range(n)]
    w = n + len(rhs)
    for c in range(n):
        piv = max(range(c, n), key=lambda i: abs(A[i][c][0]))
        if A[piv][c][0] == 0:
            raise ZeroDivisionError("singular")
        A[c], A[piv] = A[piv], A[c]
        inv = jinv(A[c][c])
        for i in range(c + 1, n):
            if all(v == 0 for v in A[i][c]):
                continue
            f = jmul(A[i][c], inv)
            for j in range(c, w):
                A[i][j] = jsub(A[i][j], jmul(f, A[c][j]))
    sols = []
    for s in range(len(rhs)):
        x = [None] * n
        for i in reversed(range(n)):
            acc = A[i][n + s]
            for j in range(i + 1, n):
                acc = jsub(acc, jmul(A[i][j], x[j]))
            x[i] = jmul(acc, jinv(A[i][i]))
        sols.append(x)
    return sols


def rank_and_inverse(M):
    """Exact rank, and M^-1 by Gauss-Jordan when M is regular."""
    n = len(M)
    A = [list(row) + [F(int(i == j)) for j in range(n)] for i, row in enumerate(M)]
    rank, row = 0, 0
    for c in range(n):
        piv = next((i for i in range(row, n) if A[i][c] != 0), None)
        if piv is None:
            continue
        A[row], A[piv] = A[piv], A[row]
        pv = A[row][c]
        A[row] = [v / pv for v in A[row]]
        for i in range(n):
            if i != row and A[i][c] != 0:
                f = A[i][c]
                A[i] = [a - f * b for a, b in zip(A[i], A[row])]
        row += 1
        rank += 1
    if rank < n:
        return rank, None
    return n, [r[n:] for r in A]


def matmul(A, B):
    Bt = list(zip(*B))
    return [[sum((a * b for a, b in zip(row, col)), row[0] * 0) for col in Bt] for row in A]


def norm_inf(M):
    return max(sum(abs(v) for v in row) for row in M)


# ----------------------------------------------------------------------------- the evaluation

def representable(q):
    """q held exactly by a binary64 (every double engine input is rounded once)."""
    if q == 0:
        return True
    d = q.denominator
    if d & (d - 1):
        return False
    n = abs(q.numerator)
    while n % 2 == 0:
        n //= 2
    return n.bit_length() <= 53


def element_of(sc, x):
    v = sc["vertices"]
    if x == sc["b"]:
        return len(v) - 2
    lo, hi = 0, len(v) - 2
    while lo < hi:  # the last e with v[e] <= x (interfaces belong to the right element)
        mid = (lo + hi + 1) // 2
        if v[mid] <= x:
            lo = mid
        else:
            hi = mid - 1
    return lo


def lin(x0, c, K, scale):
    """The jet of (x0 + t - c) * scale."""
    j = jconst((x0 - c) * scale, K)
    if K >= 1:
        j[1] = scale
    return j


def lin_abs(x0, c, K, scale, rep):
    """Majorant jet of the same: |x0 - c| when the double difference of the two
    rounded inputs is correctly rounded from the exact one (rep: both inputs are
    doubles), |x0| + |c| otherwise."""
    mag = abs(x0 - c) if rep else abs(x0) + abs(c)
    j = jconst(float(mag * abs(scale)), K)
    if K >= 1:
        j[1] = float(abs(scale))
    return j


def evaluate(sc, x0, K, conv=lambda q: q):
    """Every object at x0 with derivatives to K. conv maps the scene's rationals
    into the number type (identity for exact, Decimal for the Gaussian)."""
    if sc["target"]:
        # At x0 the one dilation eps(x0) = c d_k(x0), d_k the k-th smallest
        # distance. Near x0 (from the right) d_k follows one particle's
        # distance: |x - x_j| grows with x for x_j <= x0 (slope +1), falls for
        # x_j > x0 (-1); ordering (distance, slope) puts the one that stays
        # k-th just right of x0 in place k. The windows see eps(x) = eps0 + b t.
        c, k = sc["target"]
        d, s = sorted((abs(x0 - xj), 1 if xj <= x0 else -1) for xj in sc["particles"])[k - 1]
        eps = c * d
        out = evaluate(dict(sc, rho=eps, rhos=[eps] * len(sc["particles"]), target=None, eps_slope=c * s), x0, K, conv)
        out["support"] = eps
        out["support_slope"] = c * s
        return out
    m, p, rho = sc["m"], sc["p"], conv(sc["rho"])
    x = conv(x0)
    zero = x * 0
    enriched = sc["mode"] == "enriched"
    e = element_of(sc, x0)
    va, vb = sc["vertices"][e], sc["vertices"][e + 1]
    nodes_q = [va + (vb - va) * F(l, p) for l in range(p + 1)]
    nodes = [conv(q) for q in nodes_q]
    out = {"x": x0, "element": e}
    rx = representable(x0)
    one = jconst(zero + 1, K)

    # FE part: product form of the Lagrange basis, and its majorant.
    fe, fe_abs = [], []
    if enriched:
        for l in range(p + 1):
            jet, ajet = one, jconst(1.0, K)
            for mm in range(p + 1):
                if mm != l:
                    s = 1 / (nodes[l] - nodes[mm])
                    jet = jmul(jet, lin(x, nodes[mm], K, s))
                    ajet = jmul(ajet, lin_abs(x, nodes[mm], K, s, rx and representable(nodes_q[mm])))
            fe.append(jet)
            fe_abs.append(ajet)
        out["fe"] = [(e * p + l, nodes_q[l], [deriv(fe[l], k) for k in range(K + 1)]) for l in range(p + 1)]
        out["lemma33"] = [(r, k, sum((ipow(x - nodes[l], r) * deriv(fe[l], k) for l in range(p + 1)), zero))
                          for r in range(m + 2) for k in range(K + 1)]

    # Particles within the widest support (with per-particle dilations rho_j,
    # those outside their own support have phi = 0), z_j jets in the basis scale
    # rho (the largest rho_j), window jets in their own u_j = (x - x_j)/rho_j.
    act = [j for j, xj in enumerate(sc["particles"]) if abs(x0 - xj) <= sc["rho"]]
    zs, zabs, phis, phiabs = [], [], [], []
    for j in act:
        xj = conv(sc["particles"][j])
        rj = conv(sc["rhos"][j])
        zs.append(lin(x, xj, K, 1 / rho))
        zabs.append(lin_abs(x, xj, K, 1 / rho, rx and representable(sc["particles"][j])))
        u = lin(x, xj, K, 1 / rj)
        uabs = lin_abs(x, xj, K, 1 / rj, rx and representable(sc["particles"][j]))
        b = sc.get("eps_slope", 0)
        if K >= 1 and b != 0:  # u_j = (x - x_j)/(eps0 + b t); majorant 1/(eps0 - |b| t)
            u = jmul(lin(x, xj, K, 1), jinv(jadd(jconst(rj, K), [zero, conv(b)] + [zero] * (K - 1))))
            uabs = jmul(lin_abs(x, xj, K, 1, rx and representable(sc["particles"][j])),
                        [float(abs(F(b)) ** i / F(rj) ** (i + 1)) for i in range(K + 1)])
        ph, pa = window_jet(sc, u, K, uabs)
        phis.append(ph)
        phiabs.append(pa)

    # Powers z^n for n <= 2m. M is a Hankel matrix: M_ab = mu_{a+b},
    # mu_n = sum_j z_j^n phi(z_j).
    def powers(z, top):
        pw = [jconst(z[0] * 0 + 1, len(z) - 1)]
        for _ in range(top):
            pw.append(jmul(pw[-1], z))
        return pw
    zphi = [[jmul(w, phis[q]) for w in powers(zs[q], 2 * m)] for q in range(len(act))]
    zphia = [[jmul(w, phiabs[q]) for w in powers(zabs[q], 2 * m)] for q in range(len(act))]
    mu = [jconst(zero, K) for _ in range(2 * m + 1)]
    mua = [jconst(0.0, K) for _ in range(2 * m + 1)]
    for q in range(len(act)):
        for n in range(2 * m + 1):
            mu[n] = jadd(mu[n], zphi[q][n])
            mua[n] = jadd(mua[n], zphia[q][n])
    Mj = [[mu[a + b] for b in range(m + 1)] for a in range(m + 1)]
    Mabs = [[mua[a + b] for b in range(m + 1)] for a in range(m + 1)]

    # T (2.7); MLS: T = P(0).
    T = [jconst(zero + int(r == 0), K) for r in range(m + 1)]
    Tabs = [jconst(float(r == 0), K) for r in range(m + 1)]
    if enriched:
        for l in range(p + 1):
            zl = lin(x, nodes[l], K, 1 / rho)
            zla = lin_abs(x, nodes[l], K, 1 / rho, rx and representable(nodes_q[l]))
            pw, pwa = powers(zl, m), powers(zla, m)
            for r in range(m + 1):
                T[r] = jsub(T[r], jmul(pw[r], fe[l]))
                Tabs[r] = jadd(Tabs[r], jmul(pwa[r], fe_abs[l]))

    out["card"] = len(act)
    out["positive"] = sum(1 for ph in phis if ph[0] > 0)  # a cut Gaussian weighs its closed edge too
    M0 = [[Mj[a][b][0] for b in range(m + 1)] for a in range(m + 1)]
    out["gram"] = M0
    out["active"] = [(j, sc["particles"][j]) for j in act]
    if isinstance(zero, F):
        rank, Minv = rank_and_inverse(M0)
        out["rank"] = rank
        if Minv is None:
            out["singular"] = True
            return out
        out["M_norm"], out["Minv_norm"] = norm_inf(M0), norm_inf(Minv)
        out["kappa"] = out["M_norm"] * out["Minv_norm"]
    else:  # Decimal (the Gaussian, K = 0): M^-1 by elimination on 0-jets
        cols = solve_jets(Mj, [[jconst(zero + int(i == c), 0) for i in range(m + 1)] for c in range(m + 1)])
        Minv = [[cols[c][i][0] for c in range(m + 1)] for i in range(m + 1)]

    # alpha by Gaussian elimination on jets.
    alpha = solve_jets(Mj, [T])[0]
    out["T"] = [[deriv(T[r], k) for r in range(m + 1)] for k in range(K + 1)]
    out["alpha"] = [[deriv(alpha[r], k) for r in range(m + 1)] for k in range(K + 1)]

    # N_j^rho = P(z_j)^T alpha phi(z_j) (2.4).
    Nj = []
    for q in range(len(act)):
        acc = jconst(zero, K)
        for r in range(m + 1):
            acc = jadd(acc, jmul(zphi[q][r], alpha[r]))
        Nj.append(acc)
    out["N"] = [[deriv(Nj[q], k) for k in range(K + 1)] for q in range(len(act))]

    # Error scale (first order in eps, componentwise, in floats: every term is a
    # sum of non-negative numbers). Perturbations |dT| <= Tabs, |dM| <= Mabs give
    # |d alpha| <= |M^-1| (Tabs + Mabs |alpha|) as majorant jets; M^-1's Taylor
    # coefficients W_0 = M(x0)^-1, W_n = -W_0 sum_{i=1..n} M_i W_{n-i} are exact.
    # Then |dN_j| <= sum_r |z_j^r phi_j| (|d alpha_r| + |alpha_r|) (the second
    # term: the rounding of the last products and sums).
    n1 = m + 1
    dec = lambda v: v if isinstance(v, Decimal) else Decimal(v.numerator) / Decimal(v.denominator)
    W0 = [[dec(v) for v in row] for row in Minv]
    W = [W0]
    for n in range(1, K + 1):  # in 80-digit decimal: the W_n only enter the scale
        acc = [[Decimal(0)] * n1 for _ in range(n1)]
        for i in range(1, n + 1):
            Mi = [[dec(mu[a + b][i]) for b in range(n1)] for a in range(n1)]
            P = matmul(Mi, W[n - i])
            acc = [[u + v for u, v in zip(r1, r2)] for r1, r2 in zip(acc, P)]
        W.append([[-v for v in row] for row in matmul(W0, acc)])
    Wabs = [[[abs(float(W[n][i][c])) for n in range(K + 1)] for c in range(n1)] for i in range(n1)]
    aabs = [[abs(float(v)) for v in a] for a in alpha]
    dT = [list(Tabs[r]) for r in range(n1)]
    for a in range(n1):
        for b in range(n1):
            dT[a] = jadd(dT[a], jmul(Mabs[a][b], aabs[b]))
    dalpha = []
    for i in range(n1):
        acc = jconst(0.0, K)
        for c in range(n1):
            acc = jadd(acc, jmul(Wabs[i][c], dT[c]))
        dalpha.append(acc)
    Nscale = []
    for q in range(len(act)):
        acc = jconst(0.0, K)
        for r in range(n1):
            acc = jadd(acc, jmul(zphia[q][r], jadd(dalpha[r], aabs[r])))
        Nscale.append([deriv(acc, k) for k in range(K + 1)])
    out["N_scale"] = Nscale
    out["alpha_scale"] = [[deriv(dalpha[r], k) for r in range(n1)] for k in range(K + 1)]

    # Diffuse (GMLS) operator coefficients c_j^(k), k = 0..m, MLS mode, exact
    # windows: the k-th derivative at x0 of the weighted least-squares fit of
    # the data e_j, computed in the unshifted, unscaled monomials y^a (not the
    # tool's basis): G b = V^T Phi e_j with V_ja = x_j^a, G = V^T Phi V, and
    # c_j^(k) = sum_a b_a (a)_k x0^(a-k). Its error scale is that of the
    # scaled-basis solve M alpha = T with T = (-1)^k k!/rho^k e_k (the tool's
    # right-hand side): |d alpha| <= |M^-1| (|T| + |M| |alpha|), then as N_scale.
    if not enriched and isinstance(zero, F):
        xs = [sc["particles"][j] for j in act]
        ph0 = [phis[q][0] for q in range(len(act))]
        G = [[sum((ph0[q] * xs[q] ** (a + b) for q in range(len(act))), zero) for b in range(n1)] for a in range(n1)]
        _, Ginv = rank_and_inverse(G)
        diffuse = [[zero] * n1 for _ in act]
        for q in range(len(act)):
            rhs = [ph0[q] * xs[q] ** a for a in range(n1)]
            b = [sum((Ginv[a][c] * rhs[c] for c in range(n1)), zero) for a in range(n1)]
            for k in range(n1):
                diffuse[q][k] = sum((b[a] * F(factorial(a), factorial(a - k)) * x0 ** (a - k) for a in range(k, n1)), zero)
        out["diffuse"] = diffuse
        Minv_abs = [[abs(float(v)) for v in row] for row in Minv]
        M0abs = [[float(Mabs[a][b][0]) for b in range(n1)] for a in range(n1)]
        scale = [[0.0] * n1 for _ in act]
        for k in range(n1):
            Tk = [F((-1) ** k * factorial(k)) / sc["rho"] ** k if r == k else zero for r in range(n1)]
            al = [sum((Minv[r][c] * Tk[c] for c in range(n1)), zero) for r in range(n1)]
            aa = [abs(float(v)) for v in al]
            dT = [abs(float(Tk[a])) + sum(M0abs[a][b] * aa[b] for b in range(n1)) for a in range(n1)]
            da = [sum(Minv_abs[r][c] * dT[c] for c in range(n1)) for r in range(n1)]
            for q in range(len(act)):
                scale[q][k] = sum(float(zphia[q][r][0]) * (da[r] + aa[r]) for r in range(n1))
        out["diffuse_scale"] = scale
        # Self-check: the coefficients reproduce the derivatives of y^r, r <= m.
        for r in range(n1):
            for k in range(n1):
                s = sum((xs[q] ** r * diffuse[q][k] for q in range(len(act))), zero)
                want = F(factorial(r), factorial(r - k)) * x0 ** (r - k) if k <= r else zero
                assert s == want, (sc["path"], x0, "diffuse", r, k, s, want)

    # Self-checks of this reference (exact): reproduction of the shifted monomials
    # u(y) = ((x0 - y)/rho)^r, r <= m, and its derivatives: sum_i u(x_i) N_i^h(k)
    # + sum_j u(x_j) N_j(k) = (-1)^k k!/rho^k delta_rk.
    if isinstance(zero, F):
        for r in range(m + 1):
            for k in range(K + 1):
                s = sum((((x - xj) / rho) ** r * out["N"][q][k] for q, (j, xj) in enumerate(out["active"])), zero)
                if enriched:
                    s += sum((((x - nodes[l]) / rho) ** r * deriv(fe[l], k) for l in range(p + 1)), zero)
                want = F((-1) ** k * factorial(k) * int(r == k)) / rho ** k  # d^k/dx^k ((x0 - x)/rho)^r at x0
                assert s == want, (sc["path"], x0, r, k, s, want)
    return out


# ----------------------------------------------------------------------------- points

def audit_points(sc):
    """The audit's points at AUDIT_SAMPLES per element: domain ends, FE nodes,
    samples x_e + i h_e/n, support edges x_j +- rho, window breaks x_j +- c rho
    (the ends c of the window's pieces), the scene's sample points; inside [a, b], deduplicated."""
    a, b = sc["a"], sc["b"]
    pts = {a, b}
    v = sc["vertices"]
    for e in range(len(v) - 1):
        h = v[e + 1] - v[e]
        pts.update(v[e] + h * F(l, sc["p"]) for l in range(sc["p"] + 1))
        pts.update(v[e] + h * F(i, AUDIT_SAMPLES) for i in range(1, AUDIT_SAMPLES))
    breaks = [hi for hi, _ in sc["pieces"]] if sc["pieces"] else [F(1)]
    for xj, rho in zip(sc["particles"], sc["rhos"]):
        for r in breaks:
            pts.update((xj - r * rho, xj + r * rho))
    pts.update(sc["points"])
    return sorted(q for q in pts if a <= q <= b)


def eval_points(sc):
    pts = sc["points"] or audit_points(sc)
    cap = max_eval_points(sc["m"])
    if len(pts) <= cap:
        return pts, 1
    s = 2
    while len(pts[::s]) + 1 > cap:
        s += 1
    kept = pts[::s]
    if kept[-1] != pts[-1]:
        kept.append(pts[-1])
    return kept, s


# ----------------------------------------------------------------------------- output

def qtext(q):
    if isinstance(q, Decimal):
        return "0" if q == 0 else format(q, ".60e")
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


def ftext(q):
    """A scale, to 6 significant digits (a float text; scales need no more)."""
    v = float(q)
    return "0" if v == 0 else format(v, ".6e")


def point_json(ev, K):
    d = {"x": qtext(ev["x"]), "element": ev["element"], "K": K, "card": ev["card"],
         "positive": ev["positive"],
         # M is Hankel, M_ab = gram_moments[a + b]
         "gram_moments": [qtext(ev["gram"][0][n]) if n <= len(ev["gram"]) - 1 else qtext(ev["gram"][n - len(ev["gram"]) + 1][-1])
                          for n in range(2 * len(ev["gram"]) - 1)],
         "T": [[qtext(v) for v in row] for row in ev["T"]],
         "alpha": [[qtext(v) for v in row] for row in ev["alpha"]],
         "particles": [{"index": j, "x": qtext(xj), "d": [qtext(v) for v in ev["N"][q]],
                        "err_scale": [ftext(v) for v in ev["N_scale"][q]],
                        **({"diffuse": [qtext(v) for v in ev["diffuse"][q]],
                            "diffuse_err_scale": [ftext(v) for v in ev["diffuse_scale"][q]]} if "diffuse" in ev else {})}
                       for q, (j, xj) in enumerate(ev["active"])],
         "alpha_err_scale": [[ftext(v) for v in row] for row in ev["alpha_scale"]]}
    if "support" in ev:
        d["support"] = qtext(ev["support"])
        d["support_slope"] = qtext(ev["support_slope"])
    if "fe" in ev:
        d["fe"] = [{"node": i, "x": qtext(xi), "d": [qtext(v) for v in dv]} for i, xi, dv in ev["fe"]]
        d["lemma33"] = [{"r": r, "k": k, "value": qtext(v)} for r, k, v in ev["lemma33"]]
    return d  # the norms of M are in the audit points, which hold every sample point


def scene_reference(rel):
    sc = read_scene(os.path.join(ROOT, rel))
    sc["path"] = rel
    if sc["window"] == "gaussian" and sc["K_scene"] > 0:
        raise Skip("the Gaussian window is C^0 and the scene asks for derivatives: the tool refuses the scene (exit 2)")
    exact = sc["window"] != "gaussian"
    K = 0 if not exact else min(2 if sc["mode"] == "mls" else min(sc["p"], 2), smoothness(sc["pieces"]))
    doc = {"format": FORMAT,
           "provenance": {"generator": "tests/reference/shapes.py", "scene": rel,
                          "scene_sha256": hashlib.sha256(sc["raw"]).hexdigest()},
           "problem": {"mode": sc["mode"], "p": sc["p"], "m": sc["m"], "window": sc["window_name"],
                       "rho": qtext(sc["rho"]) if sc["rho"] is not None else None, "K": K, "exact": exact}}
    # Audit points: regularity, rank and the norms of M (exact, rational windows only).
    regular = True
    if sc["target"]:
        doc["audit_skipped"] = "a per-target support: the audit refuses the scene (one support for every point)"
    if exact and not sc["target"]:
        apts = []
        for x0 in audit_points(sc):
            ev = evaluate_gram(sc, x0)
            apts.append(ev)
            regular = regular and "Minv_norm_inf" in ev
        doc["audit_points"] = apts
        cm = max((F(a["Minv_norm_inf"]) for a in apts if "Minv_norm_inf" in a), default=None)
        doc["C_M_exact"] = qtext(cm) if cm is not None else None
    if not regular:
        doc["eval_skipped"] = "M(x) is singular at an audit point: the reader refuses the scene for eval (exit 2)"
        doc["eval_points"] = []
        return doc
    pts, stride = eval_points(sc)
    doc["eval_point_rule"] = ("the scene's sample points" if sc["points"] else
                              f"no sample points: the audit's points (samples {AUDIT_SAMPLES})") + \
        (f", every {stride}th kept (and b)" if stride > 1 else ", all")
    conv = (lambda q: q) if exact else (lambda q: Decimal(q.numerator) / Decimal(q.denominator))
    doc["eval_points"] = [point_json(evaluate(sc, x0, K, conv), K) for x0 in pts]
    return doc


def evaluate_gram(sc, x0):
    m = sc["m"]
    act = [(xj, rj) for xj, rj in zip(sc["particles"], sc["rhos"]) if abs(x0 - xj) <= sc["rho"]]
    mu = [F(0)] * (2 * m + 1)
    for xj, rj in act:
        z = (x0 - xj) / sc["rho"]
        u = (x0 - xj) / rj
        w = window_jet(sc, [u], 0, [float(abs(u))])[0][0]
        for n in range(2 * m + 1):
            mu[n] += w
            w *= z
    M = [[mu[a + b] for b in range(m + 1)] for a in range(m + 1)]
    rank, Minv = rank_and_inverse(M)
    d = {"x": qtext(x0), "card": len(act), "positive": sum(1 for xj, rj in act if abs(x0 - xj) < rj),
         "rank": rank}
    if Minv is not None:
        mn, mi = norm_inf(M), norm_inf(Minv)
        d.update({"M_norm_inf": qtext(mn), "Minv_norm_inf": qtext(mi)})  # kappa_inf is their product
    return d


def is_cloud(path):
    """A point cloud's scene ([cloud]): held by tests/reference/clouds.py, not here."""
    with open(path, "rb") as f:
        return "cloud" in tomllib.load(f)


def scenes():
    out = []
    for g in SCENE_GLOBS:
        folder = os.path.join(ROOT, g)
        out += sorted(f"{g}/{n}" for n in os.listdir(folder)
                      if n.endswith(".toml") and not is_cloud(os.path.join(folder, n)))
    return out


def file_name(rel):
    return rel.replace("data/scenes/", "").replace("/", "__").replace(".toml", ".json")


def render_one(rel):
    try:
        doc = scene_reference(rel)
    except Skip as s:
        return rel, None, str(s)
    return rel, (json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=True) + "\n").encode(), None


def render_all(jobs=2):
    """{file name: bytes} and the skipped scenes with their reasons. The scenes
    are computed in `jobs` processes (the bytes do not depend on it)."""
    files, skipped = {}, []
    todo = scenes()
    # the costly scenes first, so that two workers finish together
    todo.sort(key=lambda r: -os.path.getsize(os.path.join(ROOT, r)) if "high_order" not in r else -10**9)
    if jobs > 1:
        import multiprocessing
        with multiprocessing.Pool(jobs) as pool:
            results = pool.map(render_one, todo, chunksize=1)
    else:
        results = [render_one(r) for r in todo]
    for rel, data, reason in sorted(results):
        if data is None:
            skipped.append((rel, reason))
        else:
            files[file_name(rel)] = data
    index = {"format": FORMAT, "files": sorted(files), "skipped": [{"scene": s, "reason": r} for s, r in skipped]}
    files["index.json"] = (json.dumps(index, sort_keys=True, indent=1) + "\n").encode()
    return files, skipped


def main(argv):
    check = "--check" in argv
    args = [a for a in argv if a != "--check"]
    folder = args[0] if args else os.path.join(ROOT, "tests/reference/shapes")
    files, skipped = render_all()
    if check:
        bad = []
        present = sorted(n for n in os.listdir(folder) if n.endswith(".json")) if os.path.isdir(folder) else []
        if present != sorted(files):
            bad.append(f"file set differs: {sorted(set(present) ^ set(files))}")
        for n, data in files.items():
            path = os.path.join(folder, n)
            if os.path.exists(path) and open(path, "rb").read() != data:
                bad.append(f"{n} is not what shapes.py writes now")
        for b in bad:
            print("shapes.py --check:", b)
        return 1 if bad else 0
    os.makedirs(folder, exist_ok=True)
    for n, data in files.items():
        with open(os.path.join(folder, n), "wb") as f:
            f.write(data)
    for s, r in skipped:
        print(f"skipped {s}: {r}")
    print(f"wrote {len(files)} files to {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
