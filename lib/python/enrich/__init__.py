"""enrich: finite elements enriched with mesh-less (EFG/MLS) particle shape functions.

The Python face of the C++ library (lib/python/module.cpp): read a scene, evaluate every
object of Section 2 of Fernandez-Mendez, Diez and Huerta at a point or at many points in
any engine, and run the checks, the conditioning audit, the convergence study and the
golden comparisons with their results as Python objects (the content of the commands'
JSON reports). lib/README.md, "Python", shows a session.

Values keep their engine's type: ``double`` gives numpy float64 arrays, ``long-double``
numpy longdouble, ``exact`` fractions.Fraction, ``mpfr:BITS`` decimal strings (or
mpmath.mpf with ``mpmath=True``). Bad input raises ValueError with the text of the
command's exit-2 line; a non-finite value of a floating engine raises NumericalBreakdown
(an ArithmeticError).
"""

import os
import sys
from fractions import Fraction

_BUILT_FOR = "@Python3_EXECUTABLE@"  # the interpreter the compiled module is for (lib/python/CMakeLists.txt)
_BUILT_VERSION = "@ENRICH_PYTHON_VERSION@"

try:
    import numpy as np

    from . import _enrich
except ImportError as e:  # another interpreter: say which one the module is for
    raise ImportError(
        f"enrich is built for {_BUILT_FOR} (Python {_BUILT_VERSION}, with numpy); this is {sys.executable} "
        f"(Python {sys.version_info[0]}.{sys.version_info[1]}): {e}. Run it through build/bin/enrich-python "
        f"(which sets PYTHONPATH and runs {_BUILT_FOR}), or configure enrich with -DPython3_EXECUTABLE=...") from e
from ._enrich import NumericalBreakdown, Scene, __version__, parse_scene, read_scene, scene_from_dict

__all__ = ["Scene", "NumericalBreakdown", "read_scene", "parse_scene", "scene_from_dict", "scene",
           "evaluate", "shape_functions", "run", "audit", "converge", "golden_check", "golden_compare", "golden_generate",
           "evaluate_cloud", "cloud_shape_functions", "audit_cloud",
           "__version__"]


def scene(source, singular_ok=False):
    """A Scene from a Scene, a path (str or os.PathLike) or a dict of TOML tables.
    singular_ok: M(x) may be singular somewhere (Remark 2.3), as the audit reads scenes."""
    if isinstance(source, Scene):
        return source
    if isinstance(source, dict):
        return scene_from_dict(source, singular_ok=singular_ok)
    if isinstance(source, (str, os.PathLike)):
        return read_scene(os.fspath(source), singular_ok=singular_ok)
    raise TypeError(f"scene: expected a Scene, a path or a dict, not {type(source).__name__}")


def _is_many(x):
    return isinstance(x, (list, tuple, np.ndarray)) and np.ndim(x) == 1


def _mpf(values, bits):
    import mpmath

    def convert(v):
        if isinstance(v, str):
            return mpmath.mpf(v)
        if isinstance(v, list):
            return [convert(e) for e in v]
        if isinstance(v, dict):
            return {k: e if k in ("particles", "fe_nodes") else convert(e) for k, e in v.items()}
        return v

    with mpmath.workprec(bits):  # each value read at the engine's precision
        return convert(values)


def evaluate(source, x, engine="double", derivatives=None, mpmath=False, diffuse=None):
    """Every object of Section 2 at x (float, int, str such as "1/3", or Fraction; a 1-D
    sequence gives a list, one dict per point), as ``enrich eval`` computes it:

    N_rho (n, K+1): d^k N_j^rho/dx^k for the particles j in ``particles`` (I_x^rho);
    M (K+1 tables (m+1, m+1)), T and alpha (K+1, m+1): M^(k), T^(k), alpha^(k) (2.7)-(2.8);
    N_h (p+1, K+1) on the nodes ``fe_nodes`` and S (m+2, K+1) the Lemma 3.3 sums S_{r,k}
    (enriched scenes only); ``extended``: the engine redid the point in wider precision;
    with a per-target support, ``support`` eps(x), ``support_slope`` (d eps/dx from the
    right, which the derivatives take) and ``support_kink``; with ``diffuse`` = D (MLS scenes; default the scene's sample.diffuse), diffuse (n, D+1):
    the diffuse (GMLS) operator coefficients c_j^(k), k <= D, of the same particles.
    Strings and floats are read exactly ("0.1" is 1/10, 0.1 the double nearest to it).
    """
    sc = scene(source)
    K = sc.derivatives if derivatives is None else derivatives
    D = sc.diffuse if diffuse is None else diffuse
    if _is_many(x):
        return [evaluate(sc, xi, engine, K, mpmath, D) for xi in x]
    point = _enrich._evaluate_point(sc, x, engine, K, D)
    if mpmath and engine.startswith("mpfr:"):
        point = _mpf(point, int(engine.split(":", 1)[1]))
    return point


def shape_functions(source, x, engine="double", derivatives=None, threads=1, alpha=False):
    """N_j^rho and its derivatives at many points, as the commands' sweeps compute them.

    Returns a dict of first (n,), count (n,), N (n, stride, K+1) and, with alpha=True,
    alpha (n, K+1, m+1):
    N[q, i, k] = d^k N_(first[q]+i)^rho/dx^k (x[q]) for i < count[q], 0 beyond. In double
    and long double the arrays are numpy's, from the batch call (core/sweep_points.hpp;
    a per-target support goes point by point through the point evaluator);
    in exact and MPFR engines N and alpha are lists of per-point tables.
    """
    sc = scene(source)
    K = sc.derivatives if derivatives is None else derivatives
    if engine in ("double", "long-double"):
        return _enrich._evaluate_many(sc, np.asarray(x, dtype=np.float64), engine, K, threads, alpha)
    points = [_enrich._evaluate_point(sc, xi, engine, K) for xi in x]
    out = {"first": np.array([p["particles"][0] if p["particles"] else 0 for p in points], dtype=np.int32),
           "count": np.array([len(p["particles"]) for p in points], dtype=np.int32),
           "N": [p["N_rho"] for p in points]}
    if alpha:
        out["alpha"] = [p["alpha"] for p in points]
    return out


def run(source, engines=None):
    """``enrich run``: the scene's checks in its engines (or ``engines``), as the report's scene entry."""
    return _enrich._run(scene(source), list(engines or []))


def audit(source, samples=4, refine=(1,), basis="scaled", threads=1):
    """``enrich audit``: the conditioning of M(x) and the engines' errors, as its JSON report.
    A path or dict may describe a scene whose M(x) is singular somewhere: the audit names
    those points (a Scene must then be read with singular_ok=True)."""
    return _enrich._audit(scene(source, singular_ok=True), samples, list(refine), basis, threads)


def converge(source, regime="", levels=0, fit_levels=0, per_element=0, engine="", targets=None, threads=1):
    """``enrich converge``: the interpolation errors over refinement levels and the fitted
    orders, as its JSON report (0 or "" keeps the scene's [converge] value)."""
    return _enrich._converge(scene(source), regime, levels, fit_levels, per_element, engine,
                             list(targets or []), threads)


def _coordinate(v):
    if isinstance(v, str):
        return v
    return str(Fraction(v))  # a float's exact binary value, an int, a Fraction


def _fractions(v):
    if isinstance(v, str):
        try:
            return Fraction(v)
        except ValueError:
            return v
    if isinstance(v, list):
        return [_fractions(e) for e in v]
    if isinstance(v, dict):
        return {k: e if k in ("text", "engine", "window", "rho", "singular") else _fractions(e) for k, e in v.items()}
    return v


def evaluate_cloud(path, x=None, engine="double", derivatives=None, diffuse=None):
    """`enrich eval` on a point-cloud scene ([cloud], data/README.md): N_j, gradient, Hessian,
    the GMLS coefficients (diffuse=True) and the consistency status per point, or the exact
    reason of a singular M(x). x: a point (d coordinates: numbers, Fractions or strings such
    as "1/3"; or one string "x,y") or a list of points; None: the scene's sample points.
    Exact values come as Fraction."""
    def one_point(p):  # "x,y", or d coordinates (numbers, Fractions, strings such as "1/3")
        return isinstance(p, str) or all(not isinstance(c, (list, tuple, np.ndarray)) and
                                         not (isinstance(c, str) and "," in c) for c in p)
    points = [] if x is None else [x] if one_point(x) else list(x)
    texts = [p if isinstance(p, str) else ",".join(_coordinate(c) for c in p) for p in points]
    D = -2 if diffuse is None else (0 if diffuse else -1)
    out = _enrich._evaluate_cloud(os.fspath(path), texts, engine, -1 if derivatives is None else derivatives, D)
    return _fractions(out) if engine == "exact" else out


def cloud_shape_functions(path, x, engine="double", derivatives=None, diffuse=False, check=False, threads=1):
    """N_j, its gradient and Hessian (and with diffuse=True the GMLS coefficients) at many points
    of a point-cloud scene, in double or long double, from the sweep the commands use
    (core/cloud_sweep.hpp). x: an (n, d) array. Returns a dict of numpy arrays in compressed rows:
    offsets (n+1,) and particles (nnz,), point i's particles being particles[offsets[i]:offsets[i+1]]
    (none where M(x) is singular); N (nnz, slots) and diffuse (nnz, slots) in x-units, the slots
    named by "slots" ("N", "dx", "dy", "dxx", "dxy", ...); singular (n,); with check=True,
    consistent (n,): (2.5) within its round-off allowance at every slot."""
    K = -1 if derivatives is None else derivatives
    return _enrich._cloud_shape_functions(os.fspath(path), np.asarray(x, dtype=np.float64), engine, K,
                                          bool(diffuse), bool(check), threads)


def audit_cloud(path, threads=1):
    """`enrich audit --report` on a point-cloud scene, as a dict (threads: the figures do not depend on it)."""
    return _enrich._audit_cloud(os.fspath(path), threads)


def golden_check(golden, engine="double"):
    """``enrich golden check``: every value of a golden file recomputed in ``engine``."""
    return _enrich._golden_check(os.fspath(golden), engine)


def golden_generate(scenes, out="data/golden", update=False):
    """``enrich golden generate``: each scene (a path) evaluated in the exact engine, written as
    OUT/<scene>.json and .csv. A golden file that exists with different content is refused
    (ValueError, nothing written) unless ``update`` (the command's ``--update``). Returns one dict
    per scene: ``json``, ``csv``, ``points``, ``values``."""
    if isinstance(scenes, (str, os.PathLike)):
        scenes = [scenes]
    return _enrich._golden_generate([os.fspath(s) for s in scenes], os.fspath(out), bool(update))


def golden_compare(golden, csv):
    """``enrich golden compare``: another code's CSV (golden layout) against a golden file."""
    return _enrich._golden_compare(os.fspath(golden), os.fspath(csv))
