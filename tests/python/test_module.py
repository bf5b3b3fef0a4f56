"""The Python module (issue 15): run by ctest's python_module from the source root, with
the built package on PYTHONPATH and the command in $ENRICH. Each value the module returns
is compared with the command's output for the same request, or with an identity that holds
exactly (partition of unity, reproduction), never only with itself. The comparison with the
command is the point here, not an independent check of the values: the module and the command
share the library, and what is under test is the binding (types, conversions, errors, the GIL).
The values are judged independently by reference_shapes and golden_other_code."""

import json
import os
import subprocess
from fractions import Fraction

import numpy as np
import pytest

import enrich

ENRICH = os.environ.get("ENRICH", "build/bin/enrich")
FIRST = "data/scenes/p1_m2_cubic_uniform.toml"
MLS = "data/golden/mls_m2_quartic_nonuniform.json"


def command(*args):
    return subprocess.run([ENRICH, *args], capture_output=True, text=True)


def first_as_dict():
    return {"mesh": {"domain": [0, 1], "elements": 4, "order": 1},
            "particles": {"spacing": "1/8", "dilation": "3/8", "window": "cubic-spline"},
            "enrichment": {"consistency": 2},
            "sample": {"points": ["0", "1/3", "1/2", "1"], "derivatives": 1}}


def test_scene_from_file_text_and_dict_read_the_same_problem():
    from_dict = enrich.scene(first_as_dict())
    text = "[mesh]\ndomain = [0, 1]\nelements = 4\norder = 1\n[particles]\nspacing = \"1/8\"\n" \
           "dilation = \"3/8\"\nwindow = \"cubic-spline\"\n[enrichment]\nconsistency = 2\n"
    from_text = enrich.parse_scene(text)
    for sc in (from_dict, from_text):
        assert sc.p == 1 and sc.m == 2 and sc.mode == "enriched"
        assert sc.rho == Fraction(3, 8)
        assert sc.particles == [Fraction(j, 8) for j in range(9)]
    a = enrich.evaluate(from_dict, "1/3", "exact", 1)
    b = enrich.evaluate(from_text, Fraction(1, 3), "exact", 1)
    assert a["N_rho"] == b["N_rho"] and a["alpha"] == b["alpha"]


def test_exact_values_are_fractions_and_the_enriched_basis_sums_to_one_exactly():
    point = enrich.evaluate(enrich.scene(first_as_dict()), "1/3", engine="exact", derivatives=1)
    assert all(isinstance(v, Fraction) for row in point["N_rho"] for v in row)
    for k, expected in ((0, 1), (1, 0)):  # (2.5) for the constant, and its derivative
        total = sum(row[k] for row in point["N_h"]) + sum(row[k] for row in point["N_rho"])
        assert total == expected
    # T^(k) = 0 for r <= p and the Lemma 3.3 sums S_{0,0} = 1, S_{1,0} = 0 (degree p reproduced)
    assert point["S"][0][0] == 1 and point["S"][1][0] == 0


def test_double_values_equal_the_eval_commands_bit_for_bit():
    out = command("eval", FIRST, "--x", "1/3", "--x", "0.7", "--engine", "double", "--derivatives", "1")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    for cli, x in zip(doc["points"], ["1/3", "0.7"]):
        point = enrich.evaluate(FIRST, x, "double", 1)
        assert isinstance(point["N_rho"], np.ndarray) and point["N_rho"].dtype == np.float64
        assert point["particles"] == [p["index"] for p in cli["particles"]]
        assert point["N_rho"].tolist() == [p["d"] for p in cli["particles"]]
        assert point["alpha"].tolist() == cli["alpha"]
        assert point["N_h"].tolist() == [f["d"] for f in cli["fe"]]


def test_a_grid_is_the_eval_commands_grid_exactly():
    sc = enrich.read_scene(FIRST)
    points = sc.grid("1/3:1:4")
    assert points == [Fraction(1, 3), Fraction(5, 9), Fraction(7, 9), Fraction(1)]
    out = command("eval", FIRST, "--grid", "1/3:1:4", "--engine", "exact", "--derivatives", "0")
    assert out.returncode == 0, out.stderr
    assert [Fraction(p["x"]) for p in json.loads(out.stdout)["points"]] == points
    for bad, why in (("0:1:1", "2 ≤ N"), ("1:0:3", "A < B"), ("0:2:3", "outside the domain"), ("0:1", "A:B:N")):
        with pytest.raises(ValueError, match=why):
            sc.grid(bad)


def test_the_array_call_is_the_sweep_and_gives_the_one_point_values_bit_for_bit():
    x = np.linspace(0, 1, 1001)
    for engine, dtype in (("double", np.float64), ("long-double", np.longdouble)):
        batch = enrich.shape_functions(FIRST, x, engine, derivatives=1, alpha=True)
        assert batch["N"].dtype == dtype and batch["N"].shape[0] == x.size and batch["N"].shape[2] == 2
        for q in (0, 1, 137, 500, 999, 1000):
            point = enrich.evaluate(FIRST, float(x[q]), engine, 1)
            assert batch["first"][q] == point["particles"][0]
            assert batch["count"][q] == len(point["particles"])
            n = batch["count"][q]
            assert np.array_equal(batch["N"][q, :n, :], point["N_rho"])
            assert np.all(batch["N"][q, n:, :] == 0)
            assert np.array_equal(batch["alpha"][q], point["alpha"])
    assert "alpha" not in enrich.shape_functions(FIRST, x)
    # Two threads: the same values.
    assert np.array_equal(enrich.shape_functions(FIRST, x, threads=2)["N"], enrich.shape_functions(FIRST, x)["N"])


def test_double_within_a_few_eps_of_exact_through_the_array_call():
    x = [Fraction(i, 64) for i in range(65)]
    exact = enrich.shape_functions(FIRST, x, "exact", derivatives=1)
    fast = enrich.shape_functions(FIRST, np.array([float(v) for v in x]), "double", derivatives=1)
    eps = np.finfo(np.float64).eps
    rho = float(enrich.read_scene(FIRST).rho)
    for q in range(len(x)):
        n = fast["count"][q]
        ref = np.array([[float(v) for v in row] for row in exact["N"][q]])
        # Per order k, relative to max_j |N_j^(k)|, or to max_j |N_j| / rho^k where every
        # N_j^(k) is 0 exactly (the derivatives' natural size; at x = 1/16 N' = 0 exactly
        # and double gives 2e-33).
        scale = np.maximum(np.max(np.abs(ref), axis=0), np.max(np.abs(ref[:, 0])) / rho ** np.arange(2))
        err = np.max(np.abs(fast["N"][q, :n, :] - ref), axis=0)
        # measured within 10 eps here (test_enrichment_properties: 40 eps on every default scene)
        assert np.all(err <= 10 * eps * scale), (q, err / (eps * scale))


def test_mpfr_values_are_decimal_strings_and_mpmath_numbers_on_request():
    point = enrich.evaluate(FIRST, "1/3", "mpfr:128", 0)
    exact = enrich.evaluate(FIRST, "1/3", "exact", 0)
    assert all(isinstance(row[0], str) for row in point["N_rho"])
    for s, q in zip(point["N_rho"], exact["N_rho"]):
        assert abs(Fraction(s[0]) - q[0]) <= Fraction(1, 2**120)
    mpmath = pytest.importorskip("mpmath")
    as_mpf = enrich.evaluate(FIRST, "1/3", "mpfr:128", 0, mpmath=True)
    assert isinstance(as_mpf["N_rho"][0][0], mpmath.mpf)
    with mpmath.workprec(128):
        assert as_mpf["N_rho"][0][0] == mpmath.mpf(point["N_rho"][0][0])


def test_mls_scene_reproduces_degree_m_exactly():
    sc = enrich.read_scene("data/scenes/golden/mls_m3_cubic_nonuniform.toml")
    assert sc.mode == "mls"
    x = Fraction(1, 8)
    point = enrich.evaluate(sc, x, "exact", 2)
    assert "N_h" not in point
    xj = [sc.particles[j] for j in point["particles"]]
    for r in range(sc.m + 1):
        for k in range(3):
            total = sum(row[k] * (x_j - x) ** r for row, x_j in zip(point["N_rho"], xj))
            assert total == ([1, 1, 2][k] if r == k else 0)


def test_diffuse_coefficients_reproduce_derivatives_and_match_the_eval_command():
    sc = enrich.read_scene("data/scenes/golden/mls_m3_diffuse_cubic.toml")
    assert sc.diffuse == 3
    x = Fraction(3, 4)
    point = enrich.evaluate(sc, x, "exact")  # the scene's sample.diffuse
    c = point["diffuse"]
    assert len(c) == len(point["particles"]) and all(len(row) == 4 for row in c)
    assert [row[0] for row in c] == [row[0] for row in point["N_rho"]]  # c^(0) = N_j
    xj = [sc.particles[j] for j in point["particles"]]
    for r in range(sc.m + 1):
        for k in range(4):
            total = sum(row[k] * (x_j - x) ** r for row, x_j in zip(c, xj))
            assert total == ([1, 1, 2, 6][k] if r == k else 0)
    out = subprocess.run([ENRICH, "eval", sc.path, "--x", "3/4", "--engine", "exact"],
                         capture_output=True, text=True, check=True)
    cli = json.loads(out.stdout)["points"][0]["particles"]
    assert [[Fraction(v) for v in q["diffuse"]] for q in cli] == c
    assert enrich.evaluate(sc, x, "exact", diffuse=-1).get("diffuse") is None
    with pytest.raises(ValueError, match="diffuse = 4"):
        enrich.evaluate(sc, x, "exact", diffuse=4)


def test_per_particle_and_per_target_supports_are_read_and_evaluated():
    sc = enrich.read_scene("data/scenes/golden/mls_m2_dilations_cubic.toml")
    assert sc.rho == max(sc.dilations) == Fraction(3, 8) and len(sc.dilations) == len(sc.particles)
    target = enrich.read_scene("data/scenes/golden/mls_m2_target_power_1_2.toml")
    assert target.rho is None and target.dilations == []
    point = enrich.evaluate(target, "1/4", "exact")
    total = sum(row[0] for row in point["N_rho"])
    assert total == 1  # the partition of unity, exactly
    # d_5(1/4) = 1/4, from the particles 0 and 1/2 alike: a kink; just right of 1/4 the 5th is 1/2 (eps falls).
    assert point["support"] == Fraction(3, 8) and point["support_kink"]
    assert point["support_slope"] == -Fraction(3, 2)
    # The array call goes point by point through the same evaluator: the same doubles.
    xs = [0.0, 0.25, 0.34375, 0.5, 1.0]
    arrays = enrich.shape_functions(target, xs)
    for q, x in enumerate(xs):
        single = enrich.evaluate(target, x, "double")
        assert arrays["first"][q] == single["particles"][0] and arrays["count"][q] == len(single["particles"])
        assert [arrays["N"][q][i][0] for i in range(arrays["count"][q])] == [row[0] for row in single["N_rho"]]
    # True derivatives see eps(x) move; at the kink 11/32 they are those from the right.
    moving = enrich.read_scene("data/scenes/golden/mls_m2_target_derivatives_wendland_c4.toml")
    kink = enrich.evaluate(moving, "11/32", "exact", 2)
    assert kink["support_kink"] and sum(row[1] for row in kink["N_rho"]) == 0 and sum(row[2] for row in kink["N_rho"]) == 0


def test_run_gives_the_report_of_the_run_command(tmp_path):
    report = tmp_path / "run.json"
    out = command("run", FIRST, "--report", str(report))
    assert out.returncode == 0, out.stderr
    expected = json.loads(report.read_text())["scenes"][0]
    assert enrich.run(FIRST) == expected
    only_double = enrich.run(FIRST, engines=["double"])
    assert {r["engine"] for r in only_double["results"]} == {"double"}
    assert all(r["status"] in ("pass", "n/a") for r in only_double["results"])


def test_audit_gives_the_report_of_the_audit_command(tmp_path):
    report = tmp_path / "audit.json"
    out = command("audit", FIRST, "--report", str(report), "--quiet")
    assert out.returncode == 0, out.stderr
    expected = json.loads(report.read_text())
    got = enrich.audit(FIRST)
    for key in ("tool", "version"):
        expected.pop(key)
    assert got == expected


def test_audit_reads_a_singular_scene_like_the_command(tmp_path):
    singular = "data/scenes/stiff/singular_one_point.toml"
    with pytest.raises(ValueError, match="M\\(x\\) is singular"):
        enrich.read_scene(singular)
    report = tmp_path / "audit.json"
    out = command("audit", singular, "--report", str(report), "--quiet")
    assert out.returncode in (0, 1), out.stderr
    expected = json.loads(report.read_text())
    for key in ("tool", "version"):
        expected.pop(key)
    assert enrich.audit(singular) == expected
    assert enrich.read_scene(singular, singular_ok=True).m == enrich.audit(singular)["m"]


def test_converge_gives_the_report_of_the_converge_command(tmp_path):
    report = tmp_path / "converge.json"
    scene = "data/scenes/converge/both.toml"
    out = command("converge", scene, "--levels", "3", "--no-times", "--quiet", "--report", str(report))
    assert out.returncode == 0, out.stderr
    expected = json.loads(report.read_text())
    got = enrich.converge(scene, levels=3)
    for doc in (expected, got):
        for level in doc["levels"]:
            level.pop("seconds")
    assert got == expected


def test_golden_check_and_compare_judge_like_the_command(tmp_path):
    assert enrich.golden_check(MLS, "double")["result"] == "pass"
    csv = tmp_path / "theirs.csv"
    theirs = subprocess.run([os.environ["GOLDEN_OTHER_CODE"], MLS], capture_output=True, text=True, check=True)
    csv.write_text(theirs.stdout)
    assert enrich.golden_compare(MLS, csv)["result"] == "pass"
    bad = subprocess.run([os.environ["GOLDEN_OTHER_CODE"], MLS, "--perturb"], capture_output=True, text=True, check=True)
    csv.write_text(bad.stdout)
    outcome = enrich.golden_compare(MLS, csv)
    assert outcome["result"] == "fail" and outcome["exceeded"]


def test_golden_generate_writes_the_commands_files_and_keeps_its_overwrite_policy(tmp_path):
    scene = "data/scenes/golden/mls_m2_quartic_nonuniform.toml"
    ours, theirs = tmp_path / "module", tmp_path / "command"
    written = enrich.golden_generate(scene, ours)
    assert command("golden", "generate", scene, "--out", str(theirs)).returncode == 0
    assert [os.path.basename(w["json"]) for w in written] == ["mls_m2_quartic_nonuniform.json"]
    for ext in ("json", "csv"):
        name = f"mls_m2_quartic_nonuniform.{ext}"
        made = (ours / name).read_bytes()
        assert made == (theirs / name).read_bytes()
        assert made == open(f"data/golden/{name}", "rb").read()  # the committed reference
    assert written[0]["values"] == sum(1 for _ in open(ours / "mls_m2_quartic_nonuniform.csv")) - 1
    # Different content on disk is refused, nothing written; update=True replaces it.
    json_file = ours / "mls_m2_quartic_nonuniform.json"
    json_file.write_text(json_file.read_text() + " ")
    with pytest.raises(ValueError, match="exists with different content"):
        enrich.golden_generate(scene, ours)
    assert json_file.read_text().endswith(" ")
    enrich.golden_generate(scene, ours, update=True)
    assert json_file.read_bytes() == (theirs / "mls_m2_quartic_nonuniform.json").read_bytes()


@pytest.mark.parametrize("name", ["unknown_window", "dilation_zero", "too_few_particles", "mls_mode_unknown",
                                  "mls_check_hierarchy", "point_outside"])
def test_bad_scene_raises_value_error_with_the_commands_text(name):
    path = f"tests/bad_inputs/{name}.toml"
    out = command("run", path)
    assert out.returncode == 2
    line = out.stderr.strip()
    prefix = "enrich: bad input: "
    assert line.startswith(prefix)
    with pytest.raises(ValueError) as caught:
        enrich.read_scene(path)
    assert str(caught.value) == line[len(prefix):]


def test_bad_calls_raise_value_error_naming_the_field():
    sc = enrich.read_scene(FIRST)
    with pytest.raises(ValueError, match=r"^x = 2: outside the domain \[0, 1\]"):
        enrich.evaluate(sc, 2)
    with pytest.raises(ValueError, match=r"^x = nan: not a finite number"):
        enrich.evaluate(sc, float("nan"))
    with pytest.raises(ValueError, match=r"^x\[0\] = non-finite: outside the domain"):
        enrich.shape_functions(sc, [float("inf")])
    with pytest.raises(ValueError, match=r"^engine = quad: unknown engine"):
        enrich.evaluate(sc, 0.5, engine="quad")
    with pytest.raises(ValueError, match=r"^x\[1\] = 3/2: outside the domain"):
        enrich.shape_functions(sc, [0.5, 1.5])
    with pytest.raises(ValueError, match=r"derivatives = 3"):
        enrich.evaluate(sc, 0.5, derivatives=3)
    with pytest.raises(ValueError, match=r"^<dict>: particles\.dilation = 0: the dilation"):
        d = first_as_dict()
        d["particles"]["dilation"] = 0
        enrich.scene(d)
    with pytest.raises(ValueError, match=r"^mesh\.domain\[\] = None: not a TOML value"):
        d = first_as_dict()
        d["mesh"]["domain"] = [0, None]
        enrich.scene(d)
    with pytest.raises(ValueError, match=r"mls_m1_cubic_nonuniform.toml: enrichment\.mode = \"mls\": converge studies"):
        enrich.converge("data/scenes/golden/mls_m1_cubic_nonuniform.toml")


# ---- point clouds ----------------------------------------------------------------------
CLOUD = "data/scenes/cloud/scattered_2d_m3_power.toml"


def test_cloud_evaluation_is_the_commands():
    for engine in ("double", "exact"):
        mine = enrich.evaluate_cloud(CLOUD, engine=engine, diffuse=True)
        theirs = json.loads(command("eval", CLOUD, "--engine", engine, "--diffuse", "0").stdout)
        assert len(mine["points"]) == len(theirs["points"]) == 4
        for a, b in zip(mine["points"], theirs["points"]):
            for p, q in zip(a["particles"], b["particles"]):
                assert p["index"] == q["index"]
                if engine == "exact":
                    assert p["N"] == Fraction(q["N"])
                    assert p["hessian"] == [[Fraction(v) for v in row] for row in q["hessian"]]
                else:
                    assert p["N"] == q["N"] and p["gradient"] == q["gradient"]
            assert a["consistency"]["status"] == "pass"
    # Reproduction in global coordinates, exactly: sum_j N_j = 1, sum_j N_j x_j = x, sum_j dN_j/dx x_j = 1.
    point = enrich.evaluate_cloud(CLOUD, x=[Fraction(1, 3), "3/4"], engine="exact")["points"][0]
    assert sum(p["N"] for p in point["particles"]) == 1
    assert sum(p["N"] * p["x"][0] for p in point["particles"]) == Fraction(1, 3)
    assert sum(p["gradient"][0] * p["x"][0] for p in point["particles"]) == 1
    assert sum(p["hessian"][1][1] * p["x"][1] ** 2 for p in point["particles"]) == 2


def test_cloud_singular_point_and_audit():
    point = enrich.evaluate_cloud("data/scenes/cloud/lattice_2d_m1_wendland.toml", x="1/4,1/8")["points"][0]
    assert point["singular"]["vanishing"][0]["equation"] == "4 x - 1 = 0"
    report = enrich.audit_cloud("data/scenes/cloud/lattice_2d_m1_wendland.toml")
    assert report["summary"]["singular"] == 2 and report["summary"]["goal_met"]
    with pytest.raises(ValueError, match="coordinates"):
        enrich.evaluate_cloud(CLOUD, x=[0.5])


def test_cloud_arrays_are_the_point_evaluations():
    rng = np.random.default_rng(7)
    x = rng.uniform(0.1, 0.9, size=(300, 2))
    one = enrich.cloud_shape_functions(CLOUD, x, derivatives=2, diffuse=True, check=True)
    two = enrich.cloud_shape_functions(CLOUD, x, derivatives=2, diffuse=True, check=True, threads=2)
    for key in ("offsets", "particles", "N", "diffuse", "singular", "consistent"):
        assert np.array_equal(one[key], two[key]), key  # the split does not change a bit
    assert one["slots"] == ["N", "dx", "dy", "dxx", "dxy", "dyy"]
    assert not one["singular"].any() and one["consistent"].all()
    off, parts, N = one["offsets"], one["particles"], one["N"]
    assert off[0] == 0 and off[-1] == len(parts) == len(N)
    # The same bits as enrich.evaluate_cloud (the commands' per-point path) at a few points.
    for i in (0, 17, 299):
        point = enrich.evaluate_cloud(CLOUD, x=[repr(v) for v in x[i]], derivatives=2, diffuse=True)["points"][0]
        rows = slice(off[i], off[i + 1])
        assert [p["index"] for p in point["particles"]] == list(parts[rows])
        assert [p["N"] for p in point["particles"]] == list(N[rows, 0])
        assert [p["hessian"][0][1] for p in point["particles"]] == list(N[rows, 4])
        assert [p["diffuse"]["gradient"][1] for p in point["particles"]] == list(one["diffuse"][rows, 2])
    # Reproduction in global coordinates: sum_j N_j = 1, sum_j N_j x_j = x, sum_j d2N_j/dxdy x_j y_j = 1,
    # to about 5x the worst measured here (1.2e-11, 1.8e-11, 4.3e-7; kappa_inf(M) reaches 1e4 on this
    # scene, and the Hessian's sum cancels terms of size 1/rho^2): a sanity bound for gross errors; the
    # certified statement is `consistent`, (2.5) within its allowance.
    pos = np.array([[float(Fraction(c)) for c in p] for p in _cloud_positions()])
    for i in range(len(x)):
        rows = slice(off[i], off[i + 1])
        xj = pos[parts[rows]]
        assert abs(N[rows, 0].sum() - 1) < 1e-10
        assert np.abs(N[rows, 0] @ xj - x[i]).max() < 1e-10
        assert abs(N[rows, 4] @ (xj[:, 0] * xj[:, 1]) - 1) < 2e-6


def _cloud_positions():
    """The scene's particles, from its TOML (inline positions)."""
    import tomllib
    with open(CLOUD, "rb") as f:
        return tomllib.load(f)["cloud"]["positions"]


def test_cloud_arrays_flag_singular_points_and_refuse_bad_arrays():
    lattice = "data/scenes/cloud/lattice_2d_m1_wendland.toml"
    out = enrich.cloud_shape_functions(lattice, [[0.25, 0.125], [0.375, 0.4375]])
    assert list(out["singular"]) == [True, False]  # 1/4, 1/8: the line 4x - 1 = 0 (evaluate_cloud names it)
    assert out["offsets"][1] == 0 and out["offsets"][2] > 0
    with pytest.raises(ValueError, match=r"^x = \(an array of shape \(2, 3\)\)"):
        enrich.cloud_shape_functions(CLOUD, np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"^x\[1\] = non-finite"):
        enrich.cloud_shape_functions(CLOUD, [[0.5, 0.5], [np.nan, 0.5]])
    with pytest.raises(ValueError, match=r"^engine = exact"):
        enrich.cloud_shape_functions(CLOUD, [[0.5, 0.5]], engine="exact")
    with pytest.raises(ValueError, match=r"^derivatives = 3"):
        enrich.cloud_shape_functions(CLOUD, [[0.5, 0.5]], derivatives=3)
