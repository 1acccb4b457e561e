#!/usr/bin/env python3
"""What single precision costs: ksph (double) and ksph_float (hydro attributes
and pair arithmetic in float, positions in double) on the Sod tube and on a 3D
Sedov blast, compared on their errors against the exact solutions and on
energy conservation. Measured on the development machine (2 threads): Sod L1
of rho, v, P agree to 1.5e-4 relative, energy drift -2.2e-6 (float) against
-1.8e-6 (double); Sedov 20^3 at t = 0.05: shock radius, peak density and
energy drift agree to 4 digits. The bounds below keep a margin of about 10x
on those; a regression in either build fails here.

  test_precision.py KSPH KSPH_FLOAT INPUTS_DIR
"""
import json
import os
import subprocess
import sys
import tempfile

ksph, ksph_float, inputs = sys.argv[1:4]
failures = []


def run(binary, scene, *sets):
    out = tempfile.mkdtemp(prefix="ksph-precision-")
    p = subprocess.run([binary, "run", os.path.join(inputs, scene), "--out", out, *sets, "--kokkos-threads=2"],
                       capture_output=True, text=True, timeout=900)
    if p.returncode != 0:
        sys.exit(f"FAIL: {binary} {scene}: {p.stderr[-2000:]}")
    s = json.load(open(os.path.join(out, "summary.json")))
    return s


def expect(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


d, f = run(ksph, "sod_1d.toml"), run(ksph_float, "sod_1d.toml")
expect(d["precision"] == "double" and f["precision"] == "float", "the two builds report their precision")
for q in ["L1_rho", "L1_v", "L1_P"]:
    a, b = d["errors"][q], f["errors"][q]
    expect(abs(b - a) <= 2e-3 * a, f"Sod {q}: float {b:.6e} vs double {a:.6e} (float within 0.2% of double)")
ed, ef = d["conservation"]["energy_relative_drift"], f["conservation"]["energy_relative_drift"]
expect(abs(ef) <= abs(ed) + 5e-6, f"Sod energy drift: float {ef:.3e} vs double {ed:.3e} (float within 5e-6 more)")

sedov = ["--set", "initial.n=20", "--set", "time.end=0.05", "--set", "time.snapshots=1"]
d, f = run(ksph, "sedov_blast_3d.toml", *sedov), run(ksph_float, "sedov_blast_3d.toml", *sedov)
exact = d["errors"]["shock_radius_exact"]
rd, rf = d["errors"]["shock_radius"], f["errors"]["shock_radius"]
expect(abs(rf - rd) <= 2e-3 * exact,
       f"Sedov shock radius: float {rf:.6f}, double {rd:.6f}, exact {exact:.4f} (float within 0.2% of double)")
ed, ef = d["conservation"]["energy_relative_drift"], f["conservation"]["energy_relative_drift"]
expect(abs(ef) <= abs(ed) + 2e-5, f"Sedov energy drift: float {ef:.4e} vs double {ed:.4e} (within 2e-5 more)")
pd_, pf = d["errors"]["peak_density"], f["errors"]["peak_density"]
expect(abs(pf - pd_) <= 5e-3 * pd_, f"Sedov peak density: float {pf:.5f} vs double {pd_:.5f} (within 0.5%)")
sys.exit(1 if failures else 0)
