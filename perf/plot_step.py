#!/usr/bin/env python3
"""Plots perf/results/step.csv: particle-steps/s against threads per code,
scheme, problem and precision (left), and the parallel efficiency (right)."""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
series = defaultdict(dict)
for r in rows:
    key = (r["code"], r["scheme"], r["problem"], int(r["particles"]), r["precision"])
    series[key][int(r["threads"])] = float(r["particle_steps_per_s"])
fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5))
for key, pts in sorted(series.items()):
    code, scheme, problem, n, prec = key
    t = sorted(pts)
    label = f"{code} {scheme}, {problem} {n:.0e}".replace("e+0", "e") + f" ({prec})"
    style = "-" if code == "ksph" else "--"
    a.plot(t, [pts[k] for k in t], style, marker="o", label=label)
    if 1 in pts:
        b.plot(t, [pts[k] / (k * pts[1]) for k in t], style, marker="o", label=label)
a.set_xlabel("threads")
a.set_ylabel("particle-steps / s")
a.set_yscale("log")
a.set_title("full step, 3D")
a.legend(fontsize=6)
b.set_xlabel("threads")
b.set_ylabel("parallel efficiency (rate / (threads x 1-thread rate))")
b.set_ylim(0, 1.3)
b.set_title("strong scaling")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
