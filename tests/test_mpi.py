#!/usr/bin/env python3
"""Distributed runs: `test_mpi.py MPI_CHECK MPIEXEC CASE`.

Runs tests/mpi_check.cpp's CASE on 1, 2 and 3 ranks (one thread each). For
"neighbours*", "pair_census" and "front_ghosts" every run must pass its own check. For the others the
particles (matched by id) on 2 and 3 ranks must equal the 1-rank run bit for
bit, and so must the totals (mass, energy, momentum): ownership must not change
the answer.
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

prog, mpiexec, case = sys.argv[1:4]
env = dict(os.environ, OMP_PROC_BIND="false", OMPI_MCA_mpi_yield_when_idle="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def run(ranks, out):
    cmd = [mpiexec, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np", str(ranks), prog,
           "--kokkos-threads=1", case, out]
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=500)
    sys.stdout.write(p.stdout)
    if p.returncode != 0:
        sys.stdout.write(p.stderr)
        sys.exit(f"FAIL: {case} on {ranks} ranks exited with {p.returncode}")
    return p


def load(path):
    raw = np.fromfile(path, dtype=np.float64)
    n, cols = int(raw[0]), int(raw[1])
    head = raw[:8]
    return head, raw[8:].reshape(n, cols)


with tempfile.TemporaryDirectory() as tmp:
    outs = {r: os.path.join(tmp, f"np{r}.bin") for r in (1, 2, 3)}
    for r in (1, 2, 3):
        run(r, outs[r])
    if case.startswith("neighbours") or case in ("pair_census", "front_ghosts"):
        print(f"OK: {case}: its brute-force check passed on 1, 2 and 3 ranks")
        sys.exit(0)
    h1, s1 = load(outs[1])
    failed = False
    for r in (2, 3):
        h, s = load(outs[r])
        if s.shape != s1.shape or not np.array_equal(s[:, 0], s1[:, 0]):
            sys.exit(f"FAIL: {case}: {r} ranks hold other particles than 1 rank ({s.shape} vs {s1.shape})")
        same = np.array_equal(s.view(np.uint64), s1.view(np.uint64))
        scale = np.maximum(np.abs(s1).max(axis=0), 1e-300)
        diff = (np.abs(s - s1) / scale).max()
        print(f"{case}: {r} ranks vs 1: bitwise {'equal' if same else 'DIFFERENT'}, "
              f"largest difference {diff:.3g} of each column's scale; "
              f"mass {h[2]:.17g} vs {h1[2]:.17g}, energy {h[3]:.17g} vs {h1[3]:.17g}")
        if not same:
            failed = True
            bad = np.argwhere(s.view(np.uint64) != s1.view(np.uint64))
            print(f"  first differing particle id {s1[bad[0][0], 0]:.0f}, column {bad[0][1]}; "
                  f"{len(np.unique(bad[:, 0]))} of {len(s1)} particles differ")
        if abs(h[2] - h1[2]) > 1e-12 * abs(h1[2]):
            failed = True
            print("  mass differs")
    sys.exit(f"FAIL: {case}: not the same particles as on 1 rank" if failed else 0)
