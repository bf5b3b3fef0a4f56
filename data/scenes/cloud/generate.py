#!/usr/bin/env python3
"""Writes the point-cloud scenes of this folder (run from anywhere; exact rationals).

  lattice_2d_m1_wendland.toml     a Cartesian lattice at the minimum neighbour count
  circle_2d_m2_power.toml         particles on the unit circle: M(x) singular everywhere
  circle_2d_m2_power_jitter.toml  one particle moved off the circle by 1/1000
  scattered_3d_m2_tensor.toml     60 scattered particles in 3D from scattered_3d_60.csv
  scattered_2d_m3_power.toml      40 scattered particles in 2D, cubic MLS, (1 - r^2)^4
  lattice_3d_m1_quartic.toml      a 3 x 3 x 3 lattice, the tensor-product quartic spline
  rectilinear_2d_m2_tensor_100.toml  100 particles, tensor cubic spline: `enrich prove` proves M(x) regular
  jittered_2d_m2_radial_100.toml     100 jittered particles, radial (1 - r^2)^3: proved too (Loewner bound)
  hard/                           clouds with known outcomes (data/README.md): degenerate patterns
                                  exactly (singular, the curve named) and jittered off them by
                                  eps = 10^-1 .. 10^-6 (regular, kappa growing as eps falls); the 3D
                                  lattice at the minimum neighbour count, a boundary, a graded
                                  cloud, and clusters shrinking to points
  ../golden/cloud_*.toml          the golden catalogue's point clouds (binary-fraction inputs)
"""
import os
import random
from fractions import Fraction as F

here = os.path.dirname(os.path.abspath(__file__))


def fmt(p):
    return "[" + ", ".join('"%s"' % q for q in p) + "]"


def write(name, text):
    with open(os.path.join(here, name), "w") as f:
        f.write(text)


lattice = [[F(i, 4), F(j, 4)] for i in range(5) for j in range(5)]
write("lattice_2d_m1_wendland.toml", '''description = "A Cartesian lattice at the minimum neighbour count: 5 x 5 particles of spacing 1/4 on [0, 1]^2, linear MLS (m = 1, 3 monomials), the radial Wendland C2 window with rho = 1/4, the spacing. At a cell centre the four corners weigh (distance 0.177); on an edge midpoint only the edge's two ends (the diagonal ones lie at 0.280 > rho): M is singular, the particles lie on a line; at a particle only itself weighs (its four neighbours sit on the support's edge, where w = 0)"

[cloud]
dimension = 2
positions = [%s]
dilation = "1/4"
window = "wendland-c2"
form = "radial"

[enrichment]
consistency = 1

[sample]
grid = { lower = ["1/8", "1/8"], upper = ["7/8", "7/8"], counts = [4, 4] }
points = [["1/4", "1/8"], ["1/2", "1/2"]]
derivatives = 2
diffuse = true
''' % ", ".join(fmt(p) for p in lattice))

# The rational points of the unit circle from three Pythagorean triples, and the axes.
circle = {(F(1), F(0)), (F(0), F(1)), (F(-1), F(0)), (F(0), F(-1))}
for a, b, c in [(3, 4, 5), (5, 12, 13), (8, 15, 17)]:
    for x, y in [(a, b), (b, a)]:
        for sx in (1, -1):
            for sy in (1, -1):
                circle.add((F(sx * x, c), F(sy * y, c)))
circle = sorted(circle)
for name, jitter, desc in [
    ("circle_2d_m2_power", False,
     "Remark 2.3 (ii) in 2D: 28 rational points of the unit circle x^2 + y^2 = 1 (Pythagorean triples), quadratic MLS (m = 2, 6 monomials), the radial window (1 - r^2)^3 with rho = 5/2, which holds every particle at every point of the disc: M(x) is singular everywhere, its kernel the circle itself, the conic x^2 + y^2 - 1 = 0"),
    ("circle_2d_m2_power_jitter", True,
     "The circle of circle_2d_m2_power with one particle moved off it by 1/1000 (from (1, 0) to (1001/1000, 0)): M(x) is regular but near-singular, the audit gives its exact condition number")]:
    pts = [list(p) for p in circle]
    if jitter:
        pts[pts.index([F(1), F(0)])] = [F(1001, 1000), F(0)]
    write(name + ".toml", '''description = "%s"

[cloud]
dimension = 2
positions = [%s]
dilation = "5/2"
window = "power"
form = "radial"

[window]
exponents = [2, 3]

[enrichment]
consistency = 2

[sample]
points = [["0", "0"], ["1/3", "1/5"], ["-1/2", "1/4"]]
derivatives = 2
''' % (desc, ", ".join(fmt(p) for p in pts)))

random.seed(3)
scattered = set()
while len(scattered) < 60:
    scattered.add(tuple(F(random.randint(0, 256), 256) for _ in range(3)))
write("scattered_3d_60.csv",
      "# 60 particles in [0, 1]^3, multiples of 1/256 (generate.py, random.seed(3))\n" +
      "".join(",".join(str(q) for q in p) + "\n" for p in sorted(scattered)))
write("scattered_3d_m2_tensor.toml", '''description = "60 scattered particles in [0, 1]^3 read from a CSV file (multiples of 1/256), quadratic MLS (m = 2, 10 monomials), the tensor-product cubic spline with rho = 1/2 (a box), values, gradients, Hessians and the GMLS coefficients"

[cloud]
dimension = 3
positions_csv = "scattered_3d_60.csv"
dilation = "1/2"
window = "cubic-spline"
form = "tensor"

[enrichment]
consistency = 2

[sample]
points = [["1/2", "1/2", "1/2"], ["1/3", "2/3", "1/4"], ["0.3", "0.45", "0.6"]]
derivatives = 2
diffuse = true
''')

random.seed(7)
scattered2 = set()
while len(scattered2) < 40:
    q = random.randint(1, 64)
    scattered2.add((F(random.randint(0, q), q), F(random.randint(0, q), q)))
write("scattered_2d_m3_power.toml", '''description = "40 scattered particles in [0, 1]^2 with denominators up to 64, cubic MLS (m = 3, 10 monomials), the radial window (1 - r^2)^4 (C^3, a polynomial in r^2: rational) with rho = 1/2, values, gradients, Hessians and the GMLS coefficients"

[cloud]
dimension = 2
positions = [%s]
dilation = "1/2"
window = "power"
form = "radial"

[window]
exponents = [2, 4]

[enrichment]
consistency = 3

[sample]
points = [["1/2", "1/2"], ["1/3", "3/4"], ["0.6", "0.35"], ["1/5", "1/5"]]
derivatives = 2
diffuse = true
''' % ", ".join(fmt(p) for p in sorted(scattered2)))

lattice3 = [[F(i, 2), F(j, 2), F(k, 2)] for i in range(3) for j in range(3) for k in range(3)]
write("lattice_3d_m1_quartic.toml", '''description = "A 3 x 3 x 3 lattice of spacing 1/2 on [0, 1]^3, linear MLS (m = 1, 4 monomials), the tensor-product quartic spline with rho = 3/4 (a box of half-width 3/4): every point sees at least the 8 corners of its cell"

[cloud]
dimension = 3
positions = [%s]
dilation = "3/4"
window = "quartic-spline"
form = "tensor"

[enrichment]
consistency = 1

[sample]
grid = { lower = ["1/4", "1/4", "1/4"], upper = ["3/4", "3/4", "3/4"], counts = [2, 2, 2] }
points = [["1/2", "1/2", "1/2"], ["1/3", "1/5", "4/5"]]
derivatives = 2
diffuse = true
''' % ", ".join(fmt(p) for p in lattice3))


# ---- hard clouds with known outcomes ------------------------------------------------
# Each degenerate pattern exactly (eps = 0: M(x) singular at every point, the curve it lies on
# known) and with one particle moved off it by eps = 10^-k (regular, near-singular as eps -> 0).
os.makedirs(os.path.join(here, "hard"), exist_ok=True)


def hard(name, desc, d, pts, rho, m, points, K=0):
    write("hard/%s.toml" % name, '''description = "Hard cloud %s: %s (generate.py)"

[cloud]
dimension = %d
positions = [%s]
dilation = "%s"
window = "power"
form = "radial"

[window]
exponents = [2, 3]

[enrichment]
consistency = %d

[sample]
points = [%s]
derivatives = %d
''' % (name, desc, d, ", ".join(fmt(p) for p in pts), rho, m, ", ".join(fmt(p) for p in points), K))


PATTERNS = {
    # name: (d, m, particles, the particle moved and its direction, the curve, window, rho, points)
    "line_2d_m1": (2, 1, [(F(k, 4), F(k, 4)) for k in range(5)], 2, (F(1), F(-1)), "x - y = 0", "(1 - r^2)^3", "2",
                   [("1/3", "1/2"), ("0", "1")]),
    "ellipse_2d_m2": (2, 2, [(F(2 * (1 - t * t), 1 + t * t), F(2 * t, 1 + t * t) / 2) for t in
                             [F(0), F(1, 2), F(1), F(2), F(-1, 2), F(-1), F(-2), F(1, 3), F(-1, 3)]] + [(F(-2), F(0))],
                      0, (F(1), F(0)), "x^2 + 16 y^2 - 4 = 0", "(1 - r^2)^3", "5", [("0", "0"), ("1/2", "1/4")]),
    "plane_3d_m1": (3, 1, [(F(i, 2), F(j, 2), F(1, 2)) for i in range(3) for j in range(3)], 4, (F(0), F(0), F(1)),
                    "2 z - 1 = 0", "(1 - r^2)^3", "3", [("1/2", "1/2", "1/2"), ("1/4", "3/4", "1/3")]),
}
for name, (d, m, pts, moved, direction, curve, _, rho, points) in PATTERNS.items():
    for k in range(0, 7):
        eps = F(0) if k == 0 else F(1, 10 ** k)
        cloud = [list(p) for p in pts]
        cloud[moved] = [c + eps * u for c, u in zip(cloud[moved], direction)]
        outcome = ("M(x) singular at every point: the particles lie on %s" % curve if k == 0 else
                   "particle %d moved off %s by 1e-%d: M(x) regular, near-singular" % (moved, curve, k))
        hard("%s_eps%d" % (name, k), "eps = %s: %s" % ("0" if k == 0 else "1e-%d" % k, outcome), d, cloud, rho, m,
             [tuple(F(c) for c in p) for p in points])


# A non-uniform rectilinear cloud of 100 particles for `enrich prove` (the certified
# cell-by-cell regularity proof of a tensor-product window).
axis = [F(0), F(1, 8), F(7, 32), F(11, 32), F(15, 32), F(9, 16), F(11, 16), F(25, 32), F(29, 32), F(1)]
write("rectilinear_2d_m2_tensor_100.toml", '''description = "100 particles on a non-uniform rectilinear grid of [0, 1]^2 (gaps 3/32 to 1/8), quadratic MLS, the tensor-product cubic spline with rho = 5/16: every box of half-width 5/16 holds at least 3 x 3 particles, so M(x) is regular everywhere; `enrich prove` proves it cell by cell"

[cloud]
dimension = 2
positions = [%s]
dilation = "5/16"
window = "cubic-spline"
form = "tensor"

[enrichment]
consistency = 2

[sample]
grid = { lower = ["0", "0"], upper = ["1", "1"], counts = [5, 5] }
derivatives = 2
diffuse = true
''' % ", ".join(fmt((x, y)) for x in axis for y in axis))


# The same size with a radial window: a 10 x 10 lattice of spacing 1/9 jittered by up to 2/64 on
# each interior coordinate (multiples of 1/64; the boundary rows stay on x, y = 0, 1), for the
# radial cell-by-cell proof (the Loewner bound on boxes crossed by support circles).
random.seed(13)
coordinate = lambda k: F(0) if k == 0 else F(1) if k == 9 else F(round(F(64 * k, 9)) + random.randint(-2, 2), 64)
jittered = [(coordinate(i), coordinate(j)) for i in range(10) for j in range(10)]
write("jittered_2d_m2_radial_100.toml", '''description = "100 particles: a 10 x 10 lattice of spacing 1/9 jittered by up to 2/64 (multiples of 1/64, the boundary rows on the box's edges), quadratic MLS, the radial window (1 - r^2)^3 with rho = 5/16 (2.8 spacings, the dilation of the tensor benchmark rectilinear_2d_m2_tensor_100): `enrich prove` proves M(x) regular box by box. With rho = 1/4 it leaves boxes unproved at depth 8 along the edge x = 1, where M is regular but nearly singular (kappa_inf = 4e7 at the corner (1, 1), where 6 particles weigh, two below 2e-3); with rho = 2/9 it is refuted at (591/640, 1/640), where the 6 particles that weigh lie on the lines y = 0 and y = 3/32"

[cloud]
dimension = 2
positions = [%s]
dilation = "5/16"
window = "power"
form = "radial"

[window]
exponents = [2, 3]

[enrichment]
consistency = 2

[sample]
grid = { lower = ["0", "0"], upper = ["1", "1"], counts = [5, 5] }
derivatives = 2
diffuse = true
''' % ", ".join(fmt(p) for p in jittered))


hard("lattice_3d_m1_min",
     "a 3 x 3 x 3 lattice of spacing 1/2 at the minimum neighbour count, rho = 1/2: a cube's centre sees its 8 "
     "corners (regular); a face's centre only the face's 4 corners (singular: the plane of the face); an edge's "
     "midpoint 2 particles and a particle itself alone (Remark 2.3 (i))", 3, lattice3, "1/2", 1,
     [(F(1, 4), F(1, 4), F(1, 4)), (F(1, 4), F(1, 4), F(0)), (F(1, 4), F(0), F(0)), (F(0), F(0), F(0))])
lattice5 = [[F(i, 4), F(j, 4)] for i in range(5) for j in range(5)]
hard("boundary_2d_m2",
     "a 5 x 5 lattice of spacing 1/4, quadratic MLS, rho = 2/5: inside, 9 particles (regular); at an edge's "
     "midpoint the half disc holds 6 particles on the two lines y = 0 and y = 1/4 (singular: that pair of lines "
     "is a conic); at a corner 4 particles, fewer than 6 (Remark 2.3 (i))", 2, lattice5, "2/5", 2,
     [(F(1, 2), F(1, 2)), (F(1, 2), F(0)), (F(0), F(0))])
grades = [F(0), F(1, 16), F(1, 8), F(1, 4), F(1, 2), F(1)]
hard("graded_2d_m2",
     "a graded lattice, coordinates 0, 1/16, 1/8, 1/4, 1/2, 1 on each axis, quadratic MLS, one rho = 3/8: regular "
     "near the fine corner, singular at (3/4, 3/4) where only the coarse cell's 4 corners weigh (Remark 2.3 (i)): "
     "one dilation cannot serve a graded cloud", 2, [[x, y] for x in grades for y in grades], "3/8", 2,
     [(F(1, 16), F(1, 16)), (F(3, 16), F(1, 8)), (F(3, 4), F(3, 4))])
for k in range(1, 5):
    eps = F(1, 10 ** k)
    centres = [(F(1, 4), F(1, 4)), (F(3, 4), F(1, 4)), (F(1, 2), F(3, 4))]
    pts = [(cx + dx * eps, cy + dy * eps) for cx, cy in centres for dx, dy in [(0, 0), (1, 0), (0, 1)]]
    hard("clustered_2d_m2_eps%d" % k,
         "three clusters of 3 particles, each a right triangle of legs eps = 1e-%d around the corners of a "
         "triangle, quadratic MLS, rho = 2 (every particle weighs): regular, and as the clusters shrink towards 3 "
         "points (fewer than 6) kappa grows" % k, 2, pts, "2", 2, [(F(1, 2), F(1, 2)), (F(1, 3), F(1, 5))])


# ---- the golden catalogue's point clouds (../golden/cloud_*.toml) -----------------------
# Every input a binary fraction (a binary engine holds them exactly) except the near-circle,
# whose Pythagorean points exercise golden check's exact input shift. Few points each: the
# exact engine takes about a second a point in 3D.
golden_dir = os.path.join(os.path.dirname(here), "golden")


def golden(name, desc, d, pts, rho, window, form, m, points, K=2, diffuse=True, extra="", positions=None):
    positions = positions or "positions = [%s]" % ", ".join(fmt(p) for p in pts)
    with open(os.path.join(golden_dir, name + ".toml"), "w") as f:
        f.write('''description = "%s (data/scenes/cloud/generate.py)"

[cloud]
dimension = %d
%s
dilation = "%s"
window = "%s"
form = "%s"
%s
[enrichment]
consistency = %d

[sample]
points = [%s]
derivatives = %d
diffuse = %s
''' % (desc, d, positions, rho, window, form, extra, m, ", ".join(fmt(p) for p in points), K,
       "true" if diffuse else "false"))


golden("cloud_2d_m1_lattice_tensor_cubic",
       "5 x 5 lattice of spacing 1/4, linear MLS, the tensor-product cubic spline, rho = 3/8 (a box): "
       "a corner, an edge, a particle, the spline's breakpoint and particles on the box's edge", 2, lattice,
       "3/8", "cubic-spline", "tensor", 1,
       [(F(1, 8), F(1, 8)), (F(1, 4), F(1, 4)), (F(3, 8), F(1, 2)), (F(7, 16), F(5, 8)), (F(1), F(1)),
        (F(0), F(1, 2))])
golden("cloud_2d_m2_lattice_radial_power",
       "5 x 5 lattice of spacing 1/4, quadratic MLS, the radial window (1 - r^2)^4, rho = 5/8", 2, lattice,
       "5/8", "power", "radial", 2,
       [(F(1, 8), F(1, 8)), (F(1, 2), F(1, 2)), (F(3, 8), F(5, 16)), (F(0), F(0)), (F(15, 16), F(1, 2))],
       extra="\n[window]\nexponents = [2, 4]\n")
golden("cloud_2d_m3_scattered_radial_power",
       "40 scattered particles of generate.py's scattered_2d_m3_power rounded to multiples of 1/64, cubic MLS, "
       "(1 - r^2)^4, rho = 1/2", 2, sorted({(F(round(x * 64), 64), F(round(y * 64), 64)) for x, y in scattered2}),
       "1/2", "power", "radial", 3,
       [(F(1, 2), F(1, 2)), (F(5, 16), F(3, 4)), (F(19, 32), F(11, 32)), (F(1, 4), F(1, 4))],
       extra="\n[window]\nexponents = [2, 4]\n")
near = [list(p) for p in circle]
near[near.index([F(1), F(0)])] = [F(1025, 1024), F(0)]
golden("cloud_2d_m2_near_circle",
       "Near-degenerate: the 28 rational points of the unit circle with (1, 0) moved to (1025/1024, 0), "
       "quadratic MLS, (1 - r^2)^3, rho = 5/2 (every particle weighs): M(x) regular, kappa about 10^8; the "
       "particles are not binary fractions, so golden check adds the exact effect of rounding them", 2, near,
       "5/2", "power", "radial", 2, [(F(0), F(0)), (F(1, 4), F(1, 8)), (F(-1, 2), F(1, 4))], K=1,
       extra="\n[window]\nexponents = [2, 3]\n")
random.seed(5)
scattered3 = set()
while len(scattered3) < 40:
    scattered3.add(tuple(F(random.randint(0, 16), 16) for _ in range(3)))
with open(os.path.join(golden_dir, "cloud_3d_40.csv"), "w") as f:
    f.write("# 40 particles in [0, 1]^3, multiples of 1/16 (data/scenes/cloud/generate.py, random.seed(5))\n" +
            "".join(",".join(str(q) for q in p) + "\n" for p in sorted(scattered3)))
golden("cloud_3d_m2_scattered_tensor_quartic",
       "40 scattered particles in [0, 1]^3 read from cloud_3d_40.csv (multiples of 1/16), quadratic MLS, the "
       "tensor-product quartic spline, rho = 1/2", 3, None, "1/2", "quartic-spline", "tensor", 2,
       [(F(1, 2), F(1, 2), F(1, 2)), (F(1, 4), F(3, 4), F(5, 8)), (F(5, 8), F(3, 8), F(1, 4))],
       positions='positions_csv = "cloud_3d_40.csv"')
golden("cloud_3d_m1_lattice_radial_wendland_c2",
       "3 x 3 x 3 lattice of spacing 1/2, linear MLS, the radial Wendland C2 window (not rational: MPFR "
       "reference values), rho = 3/4", 3, lattice3, "3/4", "wendland-c2", "radial", 1,
       [(F(1, 4), F(1, 4), F(1, 4)), (F(1, 2), F(1, 2), F(1, 2)), (F(5, 8), F(1, 8), F(3, 4)), (F(1), F(1), F(1))])
random.seed(11)
gmls = set()
while len(gmls) < 30:
    gmls.add((F(random.randint(0, 128), 128), F(random.randint(0, 128), 128)))
golden("cloud_2d_m2_scattered_radial_wendland_c4",
       "30 scattered particles in [0, 1]^2 (multiples of 1/128), quadratic MLS, the radial Wendland C4 window "
       "(GMLS codes' usual choice; MPFR reference values), rho = 1/2", 2, sorted(gmls), "1/2", "wendland-c4",
       "radial", 2, [(F(1, 2), F(1, 2)), (F(1, 4), F(3, 8)), (F(13, 16), F(11, 16))])
