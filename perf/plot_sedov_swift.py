#!/usr/bin/env python3
"""Error against wall time on the 3D Sedov blast, ksph against SWIFT SPHENIX
(perf/run_sedov_swift.sh), and the time ksph needs to reach SWIFT's error at
its middle rung (log-log interpolation along ksph's ladder).

  /usr/bin/python3 perf/plot_sedov_swift.py CSV PNG
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
codes = {}
for r in rows:
    codes.setdefault((r["code"], r["method"]), []).append(r)
fig, ax = plt.subplots(figsize=(6.4, 4.6))
for (code, method), rs in codes.items():
    rs.sort(key=lambda r: float(r["wall_seconds"]))
    t = [float(r["wall_seconds"]) for r in rs]
    e = [float(r["L1_rho_binned"]) for r in rs]
    ax.loglog(t, e, "o-" if code == "ksph" else "s--", label=f"{code} {method}")
    for r, ti, ei in zip(rs, t, e):
        ax.annotate(f"{r['n']}³", (ti, ei), textcoords="offset points", xytext=(4, 4), fontsize=7)
ax.set_xlabel("wall seconds (whole process, 2 threads)")
ax.set_ylabel("binned L1 of rho against Sedov-Taylor, t = 0.1")
ax.set_title("3D Sedov blast from the same particles")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)


def time_to(target, rs):
    """ksph's wall time at error `target`, interpolated in log-log between rungs."""
    pts = sorted((float(r["L1_rho_binned"]), float(r["wall_seconds"])) for r in rs)
    for (e0, t0), (e1, t1) in zip(pts, pts[1:]):
        if e0 <= target <= e1:
            f = (math.log(target) - math.log(e1)) / (math.log(e0) - math.log(e1))
            return math.exp(math.log(t1) + f * (math.log(t0) - math.log(t1)))
    return float("nan")


ksph = codes.get(("ksph", "default"), [])
swift = sorted(codes.get(("swift", "sphenix"), []), key=lambda r: int(r["n"]))
for s in swift:
    target, ts = float(s["L1_rho_binned"]), float(s["wall_seconds"])
    tk = time_to(target, ksph)
    print(f"SWIFT SPHENIX {s['n']}^3: L1 {target:.4f} in {ts:.1f} s; ksph reaches it in {tk:.1f} s "
          f"({tk / ts:.2f}x SWIFT's time)", file=sys.stderr)
