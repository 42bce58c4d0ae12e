#!/usr/bin/env python3
"""Compare the pattern labels of two ramp analyses (`analysis.json` of `stitch
analyze` or `stitch line-ab`) window by window: the ranges of each label in H^ for
both, and every window whose label differs.

    python3 scripts/compare_patterns.py A/ramp/analysis.json B/ramp/analysis.json
"""
import json, sys

def load(p):
    a = json.load(open(p))
    return [(w['h'], w['label']) for w in a['windows']]

def omegas(p):
    return [w.get('omega0') for w in json.load(open(p))['windows']]

def ranges(ws):
    out = []
    for h, l in ws:
        if out and out[-1][0] == l:
            out[-1][2] = h
        else:
            out.append([l, h, h])
    return out

a, b = load(sys.argv[1]), load(sys.argv[2])
n = min(len(a), len(b))
diff = [i for i in range(n) if a[i][1] != b[i][1]]
print(f"windows {len(a)} / {len(b)}; differing labels: {len(diff)} ({100*len(diff)/n:.1f}%)")
for name, ws in (("A", a), ("B", b)):
    print(f"{name}:", "; ".join(f"{l} {h0:.3f}-{h1:.3f}" for l, h0, h1 in ranges(ws)))
for i in diff:
    print(f"  window {i} H^ {a[i][0]:.4f}: {a[i][1]} -> {b[i][1]}")
# counts
from collections import Counter
print("counts A", dict(Counter(l for _, l in a)))
print("counts B", dict(Counter(l for _, l in b)))
# the frequency of the windows both runs call translated coiling
oa, ob = omegas(sys.argv[1]), omegas(sys.argv[2])
rel = sorted(ob[i] / oa[i] - 1 for i in range(n)
             if a[i][1] == b[i][1] == 'translated_coiling' and oa[i] and ob[i])
if rel:
    print(f"translated coiling omega0, B/A - 1 over {len(rel)} windows: median {100*rel[len(rel)//2]:+.2f}%, "
          f"range {100*rel[0]:+.2f}% to {100*rel[-1]:+.2f}%")
