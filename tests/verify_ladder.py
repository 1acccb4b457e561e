#!/usr/bin/env python3
"""Verification (label "verify"): the Sod resolution ladder converges near
first order in L1(rho), and the default method beats the seed's method at
every resolution.   verify_ladder.py LADDER_BINARY"""
import csv
import io
import subprocess
import sys

exe = sys.argv[1]
sizes = ["200", "400", "800", "1600", "3200"]
rows = {}
for method in ("default", "seed"):
    out = subprocess.run([exe, "--kokkos-threads=2", "sod", method, *sizes], capture_output=True, text=True,
                         check=True).stdout
    rows[method] = list(csv.DictReader(io.StringIO(out)))
fail = 0
for d, s in zip(rows["default"], rows["seed"]):
    print(f"N={d['particles']}: default L1(rho)={d['L1_rho']} order={d['order_rho']}  seed L1(rho)={s['L1_rho']}")
    if float(d["L1_rho"]) >= 0.6 * float(s["L1_rho"]):
        print("  FAIL: the default method is not clearly more accurate than the seed's")
        fail = 1
    if d["order_rho"] != "nan" and float(d["order_rho"]) < 0.8:
        print("  FAIL: L1(rho) converges slower than order 0.8")
        fail = 1
print("1 passed, 0 failed" if not fail else "0 passed, 1 failed")
sys.exit(fail)
