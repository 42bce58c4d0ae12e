#!/usr/bin/env python3
"""The coil of a finished `stitch run`: DIR/contact.csv measured over its last five
whole turns and over its last two 250-time-unit windows (the coil measure of
docs/model.md, Contact point: centre = mean contact point, Omega = least-squares slope
of the unwrapped angle, R = mean distance to the centre, radius scatter = its relative
standard deviation; "turn-to-turn" = the largest deviation of a single turn's Omega
from the five turns' mean).

    python3 scripts/coil_turns.py DIR [DIR...]
"""
import sys

import numpy as np


def measure(t, x, y):
    cx, cy = x.mean(), y.mean()
    r = np.hypot(x - cx, y - cy)
    radius = r.mean()
    theta = np.unwrap(np.arctan2(y - cy, x - cx))
    omega = abs(np.polyfit(t, theta, 1)[0])
    return omega, radius, r.std() / radius


def last_turns(t, x, y, turns=5):
    q = len(t) - len(t) // 4
    period = 2 * np.pi / measure(t[q:], x[q:], y[q:])[0]
    i0 = np.searchsorted(t, t[-1] - turns * period)
    whole = measure(t[i0:], x[i0:], y[i0:])
    each = []
    for k in range(turns):
        s = (t >= t[-1] - (k + 1) * period) & (t < t[-1] - k * period)
        each.append(measure(t[s], x[s], y[s])[0])
    each = np.array(each)
    return whole, np.max(np.abs(each / each.mean() - 1))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for d in sys.argv[1:]:
        a = np.genfromtxt(f"{d}/contact.csv", delimiter=",", names=True)
        t, x, y = a["t"], a["x"], a["y"]
        (om, rad, sc), t2t = last_turns(t, x, y)
        end = t[-1]
        w = [measure(*(v[(t >= lo) & (t < lo + 250)] for v in (t, x, y)))
             for lo in (end - 500, end - 250)]
        print(f"{d}: t = {end:.0f}; five turns: Omega {om:.4f} R {rad:.4f} "
              f"scatter {100 * sc:.2f}% turn-to-turn {100 * t2t:.2f}%; "
              f"Omega over the last two 250-unit windows {w[0][0]:.4f} {w[1][0]:.4f}")


if __name__ == "__main__":
    main()
