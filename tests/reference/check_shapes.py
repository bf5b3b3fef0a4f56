#!/usr/bin/env python3
"""Hold `enrich` against the independent reference of tests/reference/shapes.py.

    ENRICH=build/bin/enrich python3 tests/reference/check_shapes.py [--reference-dir DIR] [--no-regenerate]

Run from the repository root (or anywhere: paths are taken relative to it).
For every reference file tests/reference/shapes/*.json:

 1. the scene's SHA-256 must be the one recorded (a changed scene is noticed);
 2. `enrich eval SCENE --x ... --engine exact --derivatives K`: every value it
    prints (x, element, FE nodes and d^k N_i^h, the whole Gram matrix M, T^(k),
    alpha^(k), the particle set I_x^rho with x_j and d^k N_j^rho, the Lemma
    3.3 sums S_{r,k}, and in MLS scenes (`--diffuse m`) the diffuse operator
    coefficients c_j^(k), k <= m) must equal the reference string for string;
 3. `enrich eval ... --engine double`: for every N_j^rho(k) and alpha_r^(k),
    (and every diffuse c_j^(k)) |double - exact| <= C eps s, eps = 2^-52, s the reference's first-order
    componentwise error scale of that value (shapes.py, error_scale comment in
    evaluate()); C = BOUND_C. The largest measured |double - exact| / (eps s) is
    printed per scene. A particle the two engines disagree about (at a support
    edge |x - x_j| = rho with inputs double cannot hold) counts with the value 0;
 4. `enrich audit SCENE --report R.json` (4 samples per element): the audit's
    point set must be the reference's, and per point card I_x^rho, the number of
    particles with phi > 0, the exact rank of M, and in the scaled basis
    ||M^-1||_inf and kappa_inf = ||M||_inf ||M^-1||_inf within relative 2^-52 of
    the exact values (the audit computes both exactly and prints the rational
    converted once to double: one rounding, at most one ulp even if it
    truncates); C^M (levels[0].bases.scaled.C_M_exact, printed exactly when
    short) must equal the largest exact ||M^-1||_inf string for string; a
    singular point must be listed as singular with the same rank;
 5. the reference files must be what shapes.py writes now (regenerated in
    memory, compared byte for byte), unless --no-regenerate.

Exit 0 with a one-line summary; exit 1 naming the first mismatch (scene, x,
quantity, both values); exit 2 on a usage error.
"""
import concurrent.futures
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from decimal import Decimal
from fractions import Fraction as F

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

EPS = F(1, 2 ** 52)
# |double - exact| <= C eps s, per quantity: about twice the largest ratio
# measured over every scene (printed per scene), see tests/README.md.
BOUND_C = {"N": F(1, 100), "alpha": F(5, 100), "diffuse": F(2, 100)}
# The scale s is taken from the r-form of the window; the engine evaluates a
# window's outer half in s = 1 - r, where (1 - r^2)^3 = 8s^3 - 12s^4 + 6s^5 - s^6
# has a majorant up to 16 times larger: its scenes get that factor (measured
# ratio 0.080 for N and 0.078 for alpha, golden/mls_m1_power_2_3, x = 5/32).
# A Gaussian's scale is about its value (its evaluation has no cancellation
# to majorise), so the solve's own rounding weighs more against it: factor 32
# (measured ratios 0.18 for N and 0.32 for alpha, golden/p1_gaussian_uniform,
# x = 5/8; 0.13 and 0.16 on golden/mls_m2_medusa_gaussian).
WINDOW_FACTOR = {"power": 16, "gaussian": 32}
AUDIT_ULPS = F(1, 2 ** 52)
# The audit computes three bases exactly with double errors at every point:
# these two take 20 s and 31 s of audit alone on a 2-core machine, so their
# audit is not run here (their eval values are still compared).
AUDIT_SKIP = {"data/scenes/p3_m5_cubic_scattered_particles.toml": "audit takes ~20 s",
              "data/scenes/p4_m8_quartic_uniform.toml": "audit takes ~31 s"}


class Mismatch(Exception):
    pass


def fail(scene, x, quantity, tool, ref):
    raise Mismatch(f"{scene}: x = {x}: {quantity}: enrich {tool!r}, reference {ref!r}")


def run(args):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        raise Mismatch(f"{' '.join(args[:3])}...: exit {r.returncode}: {r.stderr.strip()[:400]}")
    return r.stdout


def has_diffuse(doc):
    return any("diffuse" in q for p in doc["eval_points"] for q in p["particles"])


def tool_eval(enrich, scene, doc, engine):
    args = [enrich, "eval", scene, "--engine", engine, "--derivatives", str(doc["problem"]["K"])]
    if has_diffuse(doc):  # every order 0..m
        args += ["--diffuse", str(doc["problem"]["m"])]
    for p in doc["eval_points"]:
        args += ["--x", p["x"]]
    return json.loads(run(args))


def compare_exact(scene, doc, out):
    n = 0
    def eq(x, what, t, r):
        nonlocal n
        if t != r:
            fail(scene, x, what, t, r)
        n += 1
    prob = doc["problem"]
    eq("-", "m", out["m"], prob["m"])
    eq("-", "mode", out["mode"], prob["mode"])
    eq("-", "rho", out["rho"], prob["rho"])
    eq("-", "window", out["window"], prob["window"])
    if prob["mode"] == "enriched":
        eq("-", "p", out["p"], prob["p"])
    eq("-", "number of points", len(out["points"]), len(doc["eval_points"]))
    for tp, rp in zip(out["points"], doc["eval_points"]):
        x = rp["x"]
        eq(x, "x", tp["x"], x)
        eq(x, "element", tp["element"], rp["element"])
        eq(x, "support eps(x) (per-target)", tp.get("support"), rp.get("support"))
        eq(x, "support slope from the right (per-target)", tp.get("support_slope"), rp.get("support_slope"))
        m1 = prob["m"] + 1
        mom = rp["gram_moments"]
        for a in range(m1):
            for b in range(m1):
                eq(x, f"M[{a}][{b}]", tp["gram"][a][b], mom[a + b])
        for name in ("T", "alpha"):
            eq(x, f"{name} orders", len(tp[name]), len(rp[name]))
            for k, (trow, rrow) in enumerate(zip(tp[name], rp[name])):
                for r, (tv, rv) in enumerate(zip(trow, rrow)):
                    eq(x, f"{name}_{r}^({k})", tv, rv)
        eq(x, "I_x^rho", [q["index"] for q in tp["particles"]], [q["index"] for q in rp["particles"]])
        for tq, rq in zip(tp["particles"], rp["particles"]):
            eq(x, f"x_{rq['index']}", tq["x"], rq["x"])
            for k, (tv, rv) in enumerate(zip(tq["d"], rq["d"])):
                eq(x, f"N_{rq['index']}^rho({k})", tv, rv)
            eq(x, f"N_{rq['index']}^rho orders", len(tq["d"]), len(rq["d"]))
            if "diffuse" in rq:
                eq(x, f"c_{rq['index']} orders", len(tq["diffuse"]), len(rq["diffuse"]))
                for k, (tv, rv) in enumerate(zip(tq["diffuse"], rq["diffuse"])):
                    eq(x, f"c_{rq['index']}^({k}) (diffuse)", tv, rv)
        if prob["mode"] == "mls":
            eq(x, "fe/lemma33 absent (MLS)", "fe" in tp or "lemma33" in tp, False)
            continue
        eq(x, "FE nodes", [(f["node"], f["x"]) for f in tp["fe"]], [(f["node"], f["x"]) for f in rp["fe"]])
        for tf, rf in zip(tp["fe"], rp["fe"]):
            eq(x, f"N_{rf['node']}^h orders", len(tf["d"]), len(rf["d"]))
            for k, (tv, rv) in enumerate(zip(tf["d"], rf["d"])):
                eq(x, f"N_{rf['node']}^h({k})", tv, rv)
        eq(x, "S_{r,k} list", [(s["r"], s["k"]) for s in tp["lemma33"]], [(s["r"], s["k"]) for s in rp["lemma33"]])
        for ts, rs in zip(tp["lemma33"], rp["lemma33"]):
            eq(x, f"S_{{{rs['r']},{rs['k']}}}", ts["value"], rs["value"])
    return n


def exact_value(text):
    """A reference value: a rational, or (the Gaussian) a decimal text."""
    return F(Decimal(text)) if ("e" in text or "E" in text) else F(text)


def compare_double(scene, doc, out):
    """Returns (values compared, {quantity: (largest ratio, where)})."""
    n = 0
    worst = {"N": (F(0), ""), "alpha": (F(0), ""), "diffuse": (F(0), "")}
    window_family = doc["problem"]["window"].split("(")[0]
    if len(out["points"]) != len(doc["eval_points"]):
        fail(scene, "-", "number of points (double)", len(out["points"]), len(doc["eval_points"]))
    def check(x, what, tool, ref_text, scale_text):
        nonlocal n
        q = "N" if what.startswith("N") else "diffuse" if what.startswith("c_") else "alpha"
        err = abs(F(tool) - exact_value(ref_text))
        scale = F(scale_text)
        n += 1
        if err == 0:
            return
        C = BOUND_C[q] * WINDOW_FACTOR.get(window_family, 1)
        if scale == 0 or err > C * EPS * scale:
            fail(scene, x, f"{what} (double, |err| = {float(err):.3e} > {float(C)} eps scale = {float(C * EPS * scale):.3e})",
                 tool, ref_text)
        ratio = err / (EPS * scale)
        if ratio > worst[q][0]:
            worst[q] = (ratio, f"x = {x} {what}")
    for tp, rp in zip(out["points"], doc["eval_points"]):
        x = rp["x"]
        if F(tp["x"]) != F(x) and abs(F(tp["x"]) - F(x)) > EPS * max(abs(F(x)), 1):
            fail(scene, x, "x (double)", tp["x"], x)
        K = doc["problem"]["K"]
        tq = {q["index"]: q["d"] for q in tp["particles"]}
        tc = {q["index"]: q["diffuse"] for q in tp["particles"] if "diffuse" in q}
        rq = {q["index"]: q for q in rp["particles"]}
        for j in sorted(set(tq) | set(rq)):
            tool_d = tq.get(j, [0.0] * (K + 1))
            if j in rq:
                ref_d, sc = rq[j]["d"], rq[j]["err_scale"]
            else:  # outside I_x^rho exactly: N_j = 0 there
                ref_d, sc = ["0"] * (K + 1), ["0"] * (K + 1)
            for k in range(K + 1):
                check(x, f"N_{j}^rho({k})", tool_d[k], ref_d[k], sc[k])
            if j in rq and "diffuse" in rq[j]:
                tool_c = tc.get(j, [0.0] * len(rq[j]["diffuse"]))
                for k, (rv, rs) in enumerate(zip(rq[j]["diffuse"], rq[j]["diffuse_err_scale"])):
                    check(x, f"c_{j}^({k}) (diffuse)", tool_c[k], rv, rs)
        for k in range(K + 1):
            for r in range(doc["problem"]["m"] + 1):
                check(x, f"alpha_{r}^({k})", tp["alpha"][k][r], rp["alpha"][k][r], rp["alpha_err_scale"][k][r])
    return n, worst


def tool_audit(enrich, scene):
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "audit.json")
        subprocess.run([enrich, "audit", scene, "--report", path, "--quiet"], capture_output=True, text=True)
        if not os.path.exists(path):
            raise Mismatch(f"{scene}: enrich audit wrote no report")
        with open(path) as f:
            return json.load(f)


def compare_audit(scene, doc, rep):
    """Returns (values compared, largest relative error in ulps of 2^-52)."""
    n, worst = 0, F(0)
    ref = {F(a["x"]): a for a in doc["audit_points"]}
    got = {F(p["x"]): p for p in rep["points"]}
    if set(ref) != set(got):
        extra = sorted(set(got) - set(ref))[:3]
        missing = sorted(set(ref) - set(got))[:3]
        fail(scene, "-", "audit point set", f"extra {[str(q) for q in extra]}", f"missing {[str(q) for q in missing]}")
    singular = {F(s["x"]): s for s in rep["singular_points"]}
    for x, a in sorted(ref.items()):
        p = got[x]
        for key in ("card", "positive", "rank"):
            if p[key] != a[key]:
                fail(scene, a["x"], f"audit {key}", p[key], a[key])
            n += 1
        sb = p["bases"]["scaled"]
        if "Minv_norm_inf" not in a:
            if x not in singular or singular[x]["rank"] != a["rank"] or sb["inv_norm_inf"] is not None:
                fail(scene, a["x"], "audit singular point", singular.get(x), f"singular, rank {a['rank']}")
            n += 1
            continue
        if x in singular:
            fail(scene, a["x"], "audit singular point", "singular", "regular")
        exact = {"inv_norm_inf": F(a["Minv_norm_inf"]), "kappa_inf": F(a["Minv_norm_inf"]) * F(a["M_norm_inf"])}
        for key, want in exact.items():
            v = sb[key]
            if isinstance(v, str):  # beyond double's range: "~1eN"
                ok = v.startswith("~1e") and len(str(want.numerator // want.denominator)) - 1 == int(v[3:])
                if not ok:
                    fail(scene, a["x"], f"audit scaled {key}", v, a.get("Minv_norm_inf"))
                n += 1
                continue
            rel = abs(F(v) - want) / want
            if rel > AUDIT_ULPS:
                fail(scene, a["x"], f"audit scaled {key} (relative error {float(rel):.2e} > 2^-52)", v, str(want))
            worst = max(worst, rel / AUDIT_ULPS)
            n += 1
    cm = rep["levels"][0]["bases"]["scaled"].get("C_M_exact")
    if cm is not None or doc["C_M_exact"] is not None:
        if cm is not None and cm != doc["C_M_exact"]:
            fail(scene, "-", "audit C^M (scaled, exact)", cm, doc["C_M_exact"])
        n += cm is not None
    return n, worst


def check_scene(enrich, refdir, name):
    with open(os.path.join(refdir, name)) as f:
        doc = json.load(f)
    rel = doc["provenance"]["scene"]
    scene = os.path.join(ROOT, rel)
    with open(scene, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    if digest != doc["provenance"]["scene_sha256"]:
        fail(rel, "-", "scene SHA-256 (regenerate: python3 tests/reference/shapes.py tests/reference/shapes)",
             digest, doc["provenance"]["scene_sha256"])
    res = {"scene": rel, "exact": 0, "double": 0, "worst": {q: (F(0), "") for q in BOUND_C}, "audit": 0,
           "audit_ulps": F(0), "notes": []}
    if doc["eval_points"]:
        if doc["problem"]["exact"]:
            res["exact"] = compare_exact(rel, doc, tool_eval(enrich, scene, doc, "exact"))
        else:
            res["notes"].append("exact comparison skipped: the Gaussian window is not rational "
                                "(the exact engine refuses it); double against 80-digit decimal")
        res["double"], res["worst"] = compare_double(rel, doc, tool_eval(enrich, scene, doc, "double"))
    else:
        res["notes"].append(doc.get("eval_skipped", "no eval points"))
    if rel in AUDIT_SKIP:
        res["notes"].append("audit not run: " + AUDIT_SKIP[rel])
    elif "audit_points" in doc:
        res["audit"], res["audit_ulps"] = compare_audit(rel, doc, tool_audit(enrich, scene))
    else:
        res["notes"].append("audit not compared (" + doc.get("audit_skipped", "no exact reference for the Gaussian") + ")")
    return res


def main(argv):
    refdir = os.path.join(HERE, "shapes")
    regenerate = True
    args = list(argv)
    while args:
        a = args.pop(0)
        if a == "--reference-dir" and args:
            refdir = args.pop(0)
        elif a == "--no-regenerate":
            regenerate = False
        else:
            print(__doc__)
            return 2
    enrich = os.environ.get("ENRICH", os.path.join(ROOT, "build", "bin", "enrich"))
    if not os.access(enrich, os.X_OK):
        print(f"check_shapes: ENRICH={enrich} is not an executable")
        return 2
    with open(os.path.join(refdir, "index.json")) as f:
        index = json.load(f)
    os.chdir(ROOT)
    problems = []
    regen = None
    if regenerate:  # in its own process, beside the tool runs
        regen = subprocess.Popen([sys.executable, os.path.join(HERE, "shapes.py"), "--check", refdir],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        futures = {pool.submit(check_scene, enrich, refdir, n): n for n in index["files"]}
        results = []
        for fu in concurrent.futures.as_completed(futures):
            try:
                results.append(fu.result())
            except Mismatch as e:
                problems.append((futures[fu], str(e)))
    if regen is not None:
        text, _ = regen.communicate()
        if regen.returncode != 0:
            problems.append(("~", "reference files are not current (python3 tests/reference/shapes.py "
                                  "tests/reference/shapes): " + text.strip().replace("\n", "; ")[:600]))
    if problems:
        problems.sort()
        print("check_shapes: FAIL:", problems[0][1])
        for _, p in problems[1:]:
            print("  also:", p)
        return 1
    results.sort(key=lambda r: r["scene"])
    for r in results:
        wN, wa, wc = r["worst"]["N"], r["worst"]["alpha"], r["worst"]["diffuse"]
        line = (f"  {r['scene']:<50} exact {r['exact']:>5}  double {r['double']:>5} ratio N {float(wN[0]):.2e}"
                f" alpha {float(wa[0]):.2e}" + (f" diffuse {float(wc[0]):.2e}" if wc[1] else "") +
                f"  audit {r['audit']:>4} (max {float(r['audit_ulps']):.2f} ulp)")
        print(line + ("  [" + "; ".join(r["notes"]) + "]" if r["notes"] else ""))
    for s in index["skipped"]:
        print(f"  {s['scene']:<52} skipped: {s['reason']}")
    worst = {q: max(results, key=lambda r: r["worst"][q][0]) for q in BOUND_C}
    for q in BOUND_C:
        print(f"  largest double ratio |err| / (eps scale) for {q}: {float(worst[q]['worst'][q][0]):.4f} "
              f"({worst[q]['scene']}, {worst[q]['worst'][q][1]}); bound C = {float(BOUND_C[q])}")
    total = sum(r["exact"] + r["double"] + r["audit"] for r in results)
    print(f"check_shapes: ok: {len(results)} scenes, {total} values "
          f"({sum(r['exact'] for r in results)} exact strings equal, {sum(r['double'] for r in results)} double "
          f"values within C eps scale (C = {float(BOUND_C['N'])} for N_j^rho, {float(BOUND_C['alpha'])} for alpha, "
          f"{float(BOUND_C['diffuse'])} for the diffuse c_j^(k)), "
          f"{sum(r['audit'] for r in results)} audit values), {len(index['skipped'])} skipped"
          + (", reference files current" if regenerate else ", regeneration not checked"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
