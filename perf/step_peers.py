#!/usr/bin/env python3
"""Runs a peer code on the benchmark problem and prints one row of
perf/results/step.csv (see perf/run_step.sh). Nothing here builds a peer.

  step_peers.py swift  BINARY SCHEME N THREADS WORKDIR   uniform box N^3 (rho 2, P 1)
  step_peers.py sphexa BINARY PROP   N THREADS WORKDIR   Sedov N^3 (--init sedov)
"""
import os
import re
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
from make_swift_ics import write as write_swift_ics  # noqa: E402  (SWIFT's layout, one writer)


def peak_rss_kb(cmd, **kw):
    """Runs cmd under GNU time's %M; returns (completed process, peak RSS in KiB)."""
    p = subprocess.run(["/usr/bin/time", "-f", "PEAK_RSS_KB %M", *cmd], capture_output=True, text=True, **kw)
    m = re.search(r"PEAK_RSS_KB (\d+)", p.stderr)
    return p, int(m.group(1)) if m else 0


def swift(binary, scheme, n, threads, work):
    d = os.path.join(work, f"swift_{scheme}_{n}")
    os.makedirs(d, exist_ok=True)
    N = n**3
    rho, P, gamma = 2.0, 1.0, 5.0 / 3.0
    # the jittered lattice of ksph's uniform_box_3d (jitter 0.2 of the spacing)
    rng = np.random.default_rng(1)
    idx = np.arange(N)
    lattice = np.stack([idx % n, (idx // n) % n, idx // (n * n)], axis=1).astype(float)
    x = (lattice + 0.5 + 0.2 * (rng.random((N, 3)) - 0.5)) / n
    write_swift_ics(os.path.join(d, "box.hdf5"), x, np.zeros((N, 3)), np.full(N, rho / N), np.full(N, 1.5771 / n),
                    np.full(N, P / ((gamma - 1) * rho)), [1.0], 3)
    with open(os.path.join(d, "box.yml"), "w") as f:
        f.write("""InternalUnitSystem:
  UnitMass_in_cgs: 1
  UnitLength_in_cgs: 1
  UnitVelocity_in_cgs: 1
  UnitCurrent_in_cgs: 1
  UnitTemp_in_cgs: 1
TimeIntegration:
  time_begin: 0.
  time_end: 0.04
  dt_min: 1e-9
  dt_max: 1e-2
Snapshots:
  basename: box
  time_first: 0.
  delta_time: 1.
Statistics:
  delta_time: 1.
SPH:
  resolution_eta: 1.5771
  CFL_condition: 0.3
InitialConditions:
  file_name: ./box.hdf5
  periodic: 1
Scheduler:
  max_top_level_cells: 16
""")
    for f in os.listdir(d):
        if f.startswith("timesteps"):
            os.remove(os.path.join(d, f))
    p, kb = peak_rss_kb([binary, "--hydro", f"--threads={threads}", "box.yml"], cwd=d)
    if p.returncode != 0:
        sys.exit(f"swift failed:\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    steps = np.loadtxt(os.path.join(d, "timesteps.txt"), comments="#", ndmin=2)
    steps = steps[steps[:, 0] >= 1]  # step 0 holds the initial density and set-up
    updates, ms = steps[:, 7].sum(), steps[:, 12].sum()
    label = {"classic": "classic (gadget2)", "default": "modern (sphenix)"}[scheme]
    print(f"swift,{label},box,{N},{threads},float,{len(steps)},{ms / 1e3:.4f},{updates / (ms / 1e3):.4e},"
          f"{kb * 1024.0 / N:.0f},,")


def sphexa(binary, prop, n, threads, work):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_PROC_BIND="false")
    cmd = ["mpirun", "--allow-run-as-root", "--bind-to", "none", "-np", "1", binary, "--init", "sedov", "-n", str(n),
           "-s", "40", "--prop", prop,
           "--ascii"]  # a build without H5Part has no HDF5 writer; nothing is written unless -w is given
    p, kb = peak_rss_kb(cmd, cwd=work, env=env)
    if p.returncode != 0:
        sys.exit(f"sphexa failed:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    # per-iteration wall times, skipping the first (set-up) iteration
    it = [float(t) for t in re.findall(r"=== Total time for iteration\(\d+\) ([0-9.eE+-]+)s", p.stdout)]
    if len(it) < 3:
        sys.exit("sphexa: no per-iteration times in its output:\n" + p.stdout[-3000:])
    sec = sum(it[1:])
    N = n**3
    print(f"sphexa,{prop},sedov,{N},{threads},double,{len(it) - 1},{sec:.4f},{N * (len(it) - 1) / sec:.4e},"
          f"{kb * 1024.0 / N:.0f},,")


if __name__ == "__main__":
    code, binary, scheme, n, threads, work = sys.argv[1:7]
    {"swift": swift, "sphexa": sphexa}[code](binary, scheme, int(n), int(threads), work)
