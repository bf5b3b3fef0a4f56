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

    ENRICH=build/bin/enrich python3 tests/reference/clouds.py --golden [GOLDEN.json...]

holds the point clouds' golden files (default data/golden/cloud_*.json) instead, read
from their problem block alone, as another code would: every exact value (M in the
scaled graded basis, N_rho and diffuse per derivative exponent) must equal the
reference, and the reference's values written as a CSV must pass `enrich golden
compare` with every value compared. Files of MPFR reference values (a radial
window in r) are counted as not checked here.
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


# ---- the golden files ------------------------------------------------------------
def graded(d, m):
    """The golden files' basis order: degree, then a_1 descending, then a_2, ..."""
    return sorted(exponents(d, m), key=lambda e: (sum(e),) + tuple(-a for a in e))


def golden_window(problem):
    name = problem["window"]
    if name.startswith("power("):
        a, b = (int(v) for v in name[len("power("):-1].split(","))
        pieces = power_window(a, b)
    else:
        pieces = window_pieces(name, {})
    if pieces is None:
        return None
    try:
        return Window(pieces, problem["form"], problem["support"] == "open")
    except ValueError:
        return None  # radial in r: MPFR reference values


def golden_reference(path, enrich):
    """Checks one golden file; returns the number of values, or None when not checked here."""
    with open(path) as f:
        doc = json.load(f)
    pb = doc["problem"]
    W = golden_window(pb)
    if W is None or "reference" in pb:
        return None
    d, m, K, rho = pb["dimension"], pb["m"], pb["derivatives"], F(pb["rho"])
    particles = [tuple(F(v) for v in p) for p in pb["particles"]]
    scene = {"d": d, "m": m, "rho": rho, "window": W, "particles": particles}
    E = graded(d, m)
    rows, count = [], 0
    for point in doc["points"]:
        x = tuple(F(v) for v in point["x"])
        where = "%s at x = %s" % (os.path.relpath(path, ROOT), ";".join(point["x"]))
        ref = reference_point(scene, x, K)
        if ref["singular"]:
            sys.exit("%s: singular here, but the golden file has values" % where)
        mine = {}
        G = [[F(0)] * len(E) for _ in E]
        for j, xj in enumerate(particles):
            z = [(xi - xji) / rho for xi, xji in zip(x, xj)]
            wv = W.values(z)
            if wv is not None:
                p = [mono(e, z, (0,) * d) for e in E]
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
            if v != mine[key]:
                sys.exit("%s: %s %s: golden %s, reference %s" % (where, key[0], key[1], v, mine[key]))
            rows.append("%s,%s,%s,%s,,%r\n" % (doc["name"], ";".join(point["x"]), key[0],
                                               ";".join(str(i) for i in key[1]), float(mine[key])))
        count += len(got)
    # The reference's values through `golden compare`, as another code's.
    csv = os.path.join(os.environ.get("TMPDIR", "/tmp"), "clouds_reference_%d.csv" % os.getpid())
    with open(csv, "w") as f:
        f.write("scene,x,quantity,indices,exact,double\n" + "".join(rows))
    run = subprocess.run([enrich, "golden", "compare", path, csv], capture_output=True, text=True, cwd=ROOT)
    os.remove(csv)
    if run.returncode != 0 or ("%d values compared, 0 over their allowance" % count) not in run.stdout:
        sys.exit("%s: golden compare of the reference's CSV: exit %d\n%s" % (path, run.returncode, run.stdout[-2000:]))
    return count


def main_golden(paths, enrich):
    paths = paths or sorted(os.path.join(ROOT, "data/golden", f)
                            for f in os.listdir(os.path.join(ROOT, "data/golden"))
                            if f.startswith("cloud_") and f.endswith(".json"))
    files = values = 0
    skipped = []
    for path in paths:
        n = golden_reference(path, enrich)
        if n is None:
            skipped.append(os.path.basename(path))
            continue
        files += 1
        values += n
    if files == 0:
        sys.exit("clouds.py --golden: no golden file with a rational window: nothing checked")
    print("clouds.py --golden: %d golden files, %d exact values equal to the independent computation and "
          "passed by golden compare; not checked here (MPFR reference values): %s"
          % (files, values, ", ".join(skipped) or "none"))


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
