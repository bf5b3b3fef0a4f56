#!/usr/bin/env python3
"""Writes a 10^6-particle cloud into DIR (not into the repository: the CSV is 19 MB), for the
audit at scale (`regenerate cloud-audit`, data/reports/perf/cloud_audit.txt):

  DIR/lattice_2d_m2_1e6.toml   a 1000 x 1000 lattice of [0, 1]^2 (spacing h = 1/999), quadratic MLS
                               (m = 2, 6 monomials), the radial window (1 - r^2)^4 with rho = 1.95 h
                               (about 12 particles weigh), 4 x 10^4 sample points on a 200 x 200 grid of
                               [1/20, 19/20]^2
  DIR/lattice_2d_m2_1e6.csv    its particles, i/999,j/999 one a line

usage: large.py DIR
"""
import os
import sys

side = 1000
if len(sys.argv) != 2:
    sys.exit(__doc__)
out = sys.argv[1]
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "lattice_2d_m2_1e6.csv"), "w") as f:
    f.writelines("%d/%d,%d/%d\n" % (i, side - 1, j, side - 1) for i in range(side) for j in range(side))
with open(os.path.join(out, "lattice_2d_m2_1e6.toml"), "w") as f:
    f.write('''description = "10^6 particles: a 1000 x 1000 lattice of [0, 1]^2, quadratic MLS, the radial window (1 - r^2)^4, rho = 1.95 spacings, 4 x 10^4 sample points"

[cloud]
dimension = 2
positions_csv = "lattice_2d_m2_1e6.csv"
dilation = "39/19980"
window = "power"
form = "radial"

[window]
exponents = [2, 4]

[enrichment]
consistency = 2

[sample]
grid = { lower = ["1/20", "1/20"], upper = ["19/20", "19/20"], counts = [200, 200] }
derivatives = 0
''')
print(os.path.join(out, "lattice_2d_m2_1e6.toml"))
