"""Steady coiling at H^ = 0.86 and a pattern's spectrum, through the Python API.

    python examples/python/steady_coiling.py [--duration 600] [--out DIR]

Runs the default fluid (Pi1 = 610, Pi2 = 0.37, Pi3 = 0) at H^ = 0.86 on a still
belt, prints the coiling frequency over the last third of the run (about 0.98 with
the default h = 0.1; docs/validation.md, "Steady coiling convergence"), then
analyses the paper's kinematic meanders at that frequency and prints the peaks of
its spectrum. With matplotlib installed and --out, draws the contact point and the
spectra into DIR.
"""

import argparse
from pathlib import Path

import stitch


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=600.0, help="time units to run")
    ap.add_argument("--out", type=Path, help="write the run's outputs and figures here")
    args = ap.parse_args()

    res = stitch.run(
        {"setup": {"height": 0.86, "belt_speed": 0.0, "duration": args.duration}},
        out=None if args.out is None else args.out / "coiling",
        progress=True,
    )
    coil = res.coil
    # A contact point whose distance from the centre scatters by more than 25% is
    # not a steady coil yet (the ramps of `stitch coil` use the same threshold).
    if coil is None or coil.radius_scatter > 0.25:
        raise SystemExit("no steady coil yet: run longer (--duration)")
    print(
        f"steady coiling at H^ = 0.86: Omega_c = {coil.omega:.4f}, radius {coil.radius:.4f}, "
        f"scatter {100 * coil.radius_scatter:.2f}% over {coil.periods:.0f} turns"
    )

    rec = stitch.kinematic("meanders", omega_c=coil.omega)
    a = stitch.analyze(rec, omega_c=coil.omega)
    def ratios(axis: str) -> str:
        return ", ".join(f"{w / coil.omega:.3f}" for w in a.peak_frequencies(axis))

    print(
        f"kinematic meanders: label {a.label}; peaks of x at {ratios('x')} Omega_c, "
        f"of y at {ratios('y')} Omega_c"
    )

    if args.out is not None:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            return
        fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4))
        n = len(res.record) // 3
        ax0.plot(res.x[-n:], res.y[-n:], lw=0.5)
        ax0.set(aspect="equal", xlabel="x", ylabel="y", title="contact point (last third)")
        ax1.plot(a.omega / coil.omega, a.amp_x[-1], label="x")
        ax1.plot(a.omega / coil.omega, a.amp_y[-1], label="y")
        ax1.set(xlim=(0, 3), xlabel="omega / Omega_c", ylabel="amplitude",
                title="kinematic meanders: spectra")
        ax1.legend()
        fig.tight_layout()
        fig.savefig(args.out / "steady_coiling.png", dpi=100)
        print(f"figure: {args.out / 'steady_coiling.png'}")


if __name__ == "__main__":
    main()
