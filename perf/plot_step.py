#!/usr/bin/env python3
"""Plots perf/results/step.csv: particle-steps/s of every code, scheme,
problem and precision at 1 and at P threads (left, bars), and the parallel
efficiency of each series (right)."""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
series = defaultdict(dict)
for r in rows:
    key = (r["problem"], int(r["particles"]), r["code"], r["scheme"], r["precision"])
    series[key][int(r["threads"])] = float(r["particle_steps_per_s"])
keys = sorted(series, key=lambda k: (k[0], k[1], k[2] != "ksph", k[3], k[4]))
P = max(max(v) for v in series.values())
colour = {"ksph": "tab:blue", "swift": "tab:orange", "sphexa": "tab:green"}


def label(k):
    problem, n, code, scheme, prec = k
    return f"{problem} {n:,}: {code} {scheme} ({prec})"


fig, (a, b) = plt.subplots(1, 2, figsize=(14, 0.32 * len(keys) + 2), gridspec_kw={"width_ratios": [3, 2]})
y = range(len(keys))
for t, alpha, off in [(1, 0.45, 0.2), (P, 1.0, -0.2)]:
    vals = [series[k].get(t, 0) for k in keys]
    bars = a.barh([v + off for v in y], vals, height=0.4, alpha=alpha,
                  color=[colour.get(k[2], "grey") for k in keys], label=f"{t} thread{'s' if t > 1 else ''}")
    for bar, v in zip(bars, vals):
        if v:
            a.text(v, bar.get_y() + bar.get_height() / 2, f" {v:.2e}", va="center", fontsize=6)
a.set_yticks(list(y))
a.set_yticklabels([label(k) for k in keys], fontsize=7)
a.invert_yaxis()
a.set_xlabel("particle-steps / s (full step)")
a.set_title(f"3D full step; pale: 1 thread, solid: {P} threads (blue ksph, orange SWIFT, green SPH-EXA)", fontsize=8)
for k in keys:
    pts = series[k]
    if 1 in pts and len(pts) > 1:
        t = sorted(pts)
        b.plot(t, [pts[i] / (i * pts[1]) for i in t], "-" if k[2] == "ksph" else "--", marker="o",
               color=colour.get(k[2], "grey"), alpha=0.7)
b.set_xlabel("threads")
b.set_ylabel("parallel efficiency: rate / (threads x 1-thread rate)")
b.set_ylim(0, 1.2)
b.set_title("strong scaling (solid ksph, dashed peers)", fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
