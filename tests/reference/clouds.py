#!/usr/bin/env python3
"""Hold `enrich eval --engine exact` on point clouds against an independent computation.

    ENRICH=build/bin/enrich python3 tests/reference/clouds.py [SCENE...]

Shares no code with lib/: the scene is read here (tomllib, fractions), the
windows are the textbook forms of generate.py (the window reference), and MLS is computed in the global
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


# ---- windows phi(r) as pieces (end, coefficients in r, lowest first): the textbook
# forms of the window reference (generate.py, which test_window holds the engine to)
def window_pieces(name, table):
    if name == "cubic-spline":
        return CUBIC
    if name == "quartic-spline":
        return QUARTIC
    if name in WENDLAND:
        return WENDLAND[name]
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


# ---- exact linear algebra ----------------------------------------------------
def solve(A, b):
    """A x = b by Gauss-Jordan in Fractions; None if A is singular."""
    n = len(A)
    M = [row[:] + [b[i]] for i, row in enumerate(A)]
    for col in range(n):
        piv = next((r for r in range(col, n) if M[r][col] != 0), None)
        if piv is None:
            return None
        M[col], M[piv] = M[piv], M[col]
        inv = 1 / M[col][col]
        M[col] = [v * inv for v in M[col]]
        for r in range(n):
            if r != col and M[r][col] != 0:
                f = M[r][col]
                M[r] = [a - f * c for a, c in zip(M[r], M[col])]
    return [M[i][n] for i in range(n)]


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


def reference_point(scene, x, K):
    d, m, rho, W, P = scene["d"], scene["m"], scene["rho"], scene["window"], scene["particles"]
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
            near.append((j, [mono(e, xj, (0,) * d) for e in E], w, [t / rho for t in g], [[t / rho / rho for t in r] for r in H]))
    zero = [[F(0)] * L for _ in range(L)]

    def gram(weight):
        A = [row[:] for row in zero]
        for j, pj, w, g, H in near:
            c = weight(w, g, H)
            if c != 0:
                for a in range(L):
                    for b in range(L):
                        A[a][b] += c * pj[a] * pj[b]
        return A
    A = gram(lambda w, g, H: w)
    p = [mono(e, x, (0,) * d) for e in E]
    v = solve(A, p)
    if v is None:
        return {"singular": True, "neighbours": [j for j, *_ in near]}
    dA = [gram(lambda w, g, H, a=a: g[a]) for a in range(d)] if K >= 1 else []
    dp = [[mono(e, x, unit[a]) for e in E] for a in range(d)]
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
                q = [mono(e, x, pair[(a, b)]) for e in E]
                r = [q[i] - s1 - s2 - s3 for i, (s1, s2, s3) in
                     enumerate(zip(matvec(dA[a], dv[b]), matvec(dA[b], dv[a]), matvec(ddA, v)))]
                ddv[(a, b)] = solve(A, r)

    def dot(u, w):
        return sum(s * t for s, t in zip(u, w))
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
        # GMLS: w_j p_j^T A^-1 D p(x), the orders <= min(K, m).
        diffuse = {"N": vals["N"]}
        if min(K, m) >= 1:
            diffuse["gradient"] = [w * dot(pj, solve(A, dp[a])) for a in range(d)]
        if min(K, m) >= 2:
            diffuse["hessian"] = [[w * dot(pj, solve(A, [mono(e, x, pair[(a, b)]) for e in E])) for b in range(d)]
                                  for a in range(d)]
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


def main():
    enrich = os.environ.get("ENRICH", os.path.join(ROOT, "build/bin/enrich"))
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
