#!/usr/bin/env python3
"""Emission sidebands in the windows of a recorded sweep: for every window given a
label (default `double_coiling`), the coil frequency Omega (the largest peak of x and
y), the next peak of the same axis that is not a harmonic of it, the job's emission frequency omega_e (emissions
counted over the ramp, 2 pi N / T) and the sidebands |Omega - omega_e| and
Omega + omega_e. An independent check of the analysis: the spectra here are numpy's
(Hann window, the sweep's window length), not stitch's.

    python3 scripts/sidebands.py SWEEP_DIR [LABEL]

Prints one line per window and, per job, how many windows have their second peak
within two bins of a sideband.
"""
import csv
import json
import pathlib
import sys

import numpy as np


def peaks(t, u, count=6):
    """The `count` largest local maxima of the Hann-windowed amplitude spectrum of u."""
    u = u - u.mean()
    n = len(u)
    w = np.hanning(n)
    a = np.abs(np.fft.rfft(u * w)) * 2 / w.sum()
    dt = (t[-1] - t[0]) / (n - 1)
    om = 2 * np.pi * np.fft.rfftfreq(n, dt)
    idx = [i for i in range(2, len(a) - 1) if a[i] >= a[i - 1] and a[i] >= a[i + 1]]
    idx.sort(key=lambda i: -a[i])
    return [(om[i], a[i]) for i in idx[:count]], om[1]


def main():
    root = pathlib.Path(sys.argv[1])
    label = sys.argv[2] if len(sys.argv) > 2 else "double_coiling"
    window = json.load(open(root / "sweep.json"))["analysis"]["window"]
    print("job,h,v,omega,second,second_over_omega,omega_e,omega_minus_omega_e,"
          "omega_plus_omega_e,second_is_sideband")
    for job in sorted((root / "jobs").iterdir()):
        if not (job / "patterns.csv").exists():
            continue
        rows = [r for r in csv.DictReader(open(job / "patterns.csv")) if r["label"] == label]
        if not rows:
            continue
        done = json.load(open(job / "ramp" / "done.json"))["stats"]
        data = np.genfromtxt(job / "ramp" / "contact.csv", delimiter=",", names=True)
        t = data["t"]
        w_e = 2 * np.pi * done["emissions"] / (t[-1] - t[0])
        hits = 0
        for r in rows:
            i0 = np.searchsorted(t, float(r["t_start"]) - 1e-9)
            sl = slice(i0, i0 + window)
            best = None
            for axis in ("x", "y"):
                p, d_om = peaks(t[sl], data[axis][sl])
                if best is None or p[0][1] > best[0][0][1]:
                    best = (p, d_om)
            p, d_om = best
            omega = p[0][0]
            # The next peak that is neither the coil's nor a harmonic of it.
            others = [f for f, _ in p[1:]
                      if min(abs(f - k * omega) for k in (1, 2, 3)) > 2 * d_om]
            if not others:
                continue
            second = others[0]
            side = min(abs(second - abs(omega - w_e)), abs(second - (omega + w_e)))
            is_side = side <= 2 * d_om
            hits += is_side
            print(f"{job.name},{float(r['h']):.4f},{float(r['v']):.4f},{omega:.4f},"
                  f"{second:.4f},{second / omega:.3f},{w_e:.4f},{abs(omega - w_e):.4f},"
                  f"{omega + w_e:.4f},{is_side}")
        print(f"# {job.name}: {hits} of {len(rows)} {label} windows have their second "
              f"peak within two bins of |Omega - omega_e| or Omega + omega_e "
              f"(omega_e = {w_e:.4f})")


if __name__ == "__main__":
    main()
