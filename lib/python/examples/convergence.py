"""A convergence study from Python: the interpolation error of u^h + u^rho over refinement
levels and the fitted orders against Remark 3.3 (the content of `enrich converge --report`).

    build/bin/enrich-python lib/python/examples/convergence.py [SCENE.toml] [--levels 4] [--plot OUT.png]
"""
import argparse

import enrich


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", default="data/scenes/converge/both.toml")
    parser.add_argument("--levels", type=int, default=4)
    parser.add_argument("--plot", help="write a log-log plot of the L-infinity errors (matplotlib)")
    args = parser.parse_args()

    study = enrich.converge(args.scene, levels=args.levels)
    print(f"{args.scene}: regime {study['regime']}, engine {study['engine']}, {len(study['levels'])} levels")
    print(f"{'target':10} {'k':>2} {'fitted':>8} {'predicted':>10}  rule")
    for fit in study["fits"]:
        fitted = "-" if fit["fitted"] is None else f"{fit['fitted']:.3f}"  # None: exact or at round-off
        print(f"{fit['target']:10} {fit['k']:>2} {fitted:>8} {fit['predicted']:>10g}  {fit['rule']}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        h = [level["h"] for level in study["levels"]]
        fig, ax = plt.subplots(figsize=(7, 5))
        for target in study["levels"][0]["errors"]:
            for k in range(study["K"] + 1):
                err = [level["errors"][target]["error"][k] for level in study["levels"]]
                if all(v > 0 for v in err):
                    ax.loglog(h, err, "o-", label=f"{target}, k = {k}")
        ax.set_xlabel("h")
        ax.set_ylabel("max |(u - u^h - u^rho)^(k)|")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.savefig(args.plot, dpi=100)
        print(f"{args.plot} written")


if __name__ == "__main__":
    main()
