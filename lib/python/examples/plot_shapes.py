"""Plot the particle shape functions N_j^rho of a scene and their derivatives.

    build/bin/enrich-python lib/python/examples/plot_shapes.py SCENE.toml OUT.png [--engine double] [--points 2001]

Evaluates N_j^rho(x) and its derivatives up to the scene's sample.derivatives on a fine grid
with the batch call (enrich.shape_functions), one panel per derivative order, and, for an
enriched scene, the FE functions N_i^h from enrich.evaluate beside them.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import enrich  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("out")
    parser.add_argument("--engine", default="double", choices=["double", "long-double"])
    parser.add_argument("--points", type=int, default=2001)
    args = parser.parse_args()

    sc = enrich.read_scene(args.scene)
    a, b = (float(v) for v in sc.domain)
    x = np.linspace(a, b, args.points)
    K = sc.derivatives
    values = enrich.shape_functions(sc, x, args.engine, derivatives=K)
    particles = len(sc.particles)
    curves = np.zeros((particles, x.size, K + 1))  # curves[j, q, k] = d^k N_j^rho/dx^k (x_q)
    for q in range(x.size):
        n = values["count"][q]
        curves[values["first"][q]:values["first"][q] + n, q, :] = values["N"][q, :n, :]

    fig, axes = plt.subplots(K + 1, 1, figsize=(9, 3 * (K + 1)), sharex=True, squeeze=False)
    for k in range(K + 1):
        ax = axes[k][0]
        for j in range(particles):
            ax.plot(x, curves[j, :, k], lw=1)
        ax.set_ylabel("N_j^rho" + "'" * k)
        ax.grid(True, alpha=0.3)
    axes[-1][0].set_xlabel("x")
    title = f"{sc.path}: {sc.mode}, m = {sc.m}, rho = {sc.rho}, {sc.window}"
    fig.suptitle(title if sc.mode == "mls" else title + f", p = {sc.p}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"{args.out}: {particles} particle functions, derivatives 0..{K}, {x.size} points ({args.engine})")


if __name__ == "__main__":
    main()
