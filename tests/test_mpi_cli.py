#!/usr/bin/env python3
"""ksph under mpirun: `test_mpi_cli.py KSPH INPUTS MPIEXEC [TEST]`.

Every shipped scene (global steps, small sizes) gives bit for bit the same
particles on 2 ranks as on 1 (matched by id: rank 0 writes the ranks'
particles in rank order); a restart continues on another rank count to the
same final state; a bad state or a failed write stops every rank with one
message and a non-zero exit; individual time steps restart on another rank
count to the same particles too. With parallel HDF5 (KSPH_TEST_PARALLEL_HDF5=1)
every rank writes its own rows of each snapshot, rank after rank: the same
layout rank 0 writes from the gathered set.
"""
import json
import os
import shutil
import subprocess
import sys

from cli_harness import expect, expect_bitwise_equal, main
from shipped_scenes import SMALL

KSPH, INPUTS, MPIEXEC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), sys.argv[3]
ONLY = sys.argv[4] if len(sys.argv) > 4 else None
GLOBAL = ["--set", "physics.time_steps=global"]


def ksph(ranks, *args, env=None, cwd=None):
    e = dict(os.environ, OMP_PROC_BIND="false", OMPI_MCA_mpi_yield_when_idle="1", **(env or {}))
    cmd = [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np", str(ranks), KSPH,
           *args, "--kokkos-threads=1"]
    return subprocess.run(cmd, cwd=cwd, env=e, capture_output=True, text=True, timeout=300)


def expect_same_particles(a, b, what):
    expect_bitwise_equal(a, b, what, by_id=True)


def run_on(ranks, scene, args, tmp):
    """The scene on each rank count; returns {ranks: output folder}."""
    runs = {}
    for r in ranks:
        runs[r] = os.path.join(tmp, f"np{r}")
        p = ksph(r, "run", scene, "--out", runs[r], *args, cwd=tmp)
        expect(p.returncode == 0, f"{os.path.basename(scene)} on {r} ranks: {p.stderr[-800:]}")
    return runs


def restart_from_copy(run, k, dst, tmp, name):
    """Snapshots 0..k of `run` copied into a new folder, restarted from k on dst ranks."""
    mid = os.path.join(tmp, name)
    os.makedirs(mid)
    for j in range(k + 1):
        shutil.copy(os.path.join(run, f"snapshot_{j:04d}.h5"), mid)
    shutil.copy(os.path.join(run, "diagnostics.csv"), mid)
    p = ksph(dst, "run", "--restart", os.path.join(mid, f"snapshot_{k:04d}.h5"), cwd=tmp)
    expect(p.returncode == 0, f"{name}: {p.stderr[-800:]}")
    return mid if p.returncode == 0 else None


def last_snapshot(folder):
    return os.path.join(folder, sorted(f for f in os.listdir(folder) if f.startswith("snapshot_"))[-1])


def test_every_shipped_scene_matches_one_rank(tmp):
    for f, small in sorted(SMALL.items()):
        scene = os.path.join(INPUTS, f)
        outs = {}
        for r in (1, 2):
            outs[r] = os.path.join(tmp, f"{f}.np{r}")
            p = ksph(r, "run", scene, "--out", outs[r], *small, cwd=tmp)  # the scene's own time steps
            expect(p.returncode == 0, f"{f} on {r} ranks: rc {p.returncode}: {p.stderr[-800:]}")
        if all(os.path.exists(os.path.join(o, "summary.json")) for o in outs.values()):
            expect_same_particles(last_snapshot(outs[1]), last_snapshot(outs[2]), f"{f}: 2 ranks vs 1")
            s1 = json.load(open(os.path.join(outs[1], "summary.json")))
            s2 = json.load(open(os.path.join(outs[2], "summary.json")))
            expect(s2["ranks"] == 2 and s1["ranks"] == 1, f"{f}: summary.json names the ranks")
            expect(s2["particles"] == s1["particles"], f"{f}: summary.json counts every rank's particles")
            expect(s2["time_steps"] == s1["time_steps"], f"{f}: the same steps and particle updates")
            for k in ("mass_final", "energy_final"):
                a, b = s1["conservation"][k], s2["conservation"][k]
                expect(abs(a - b) <= 1e-12 * max(1.0, abs(a)), f"{f}: {k} {b} on 2 ranks vs {a} on 1")
            e1, e2 = s1.get("errors", {}), s2.get("errors", {})
            for k in e1:
                expect(e1[k] == e2.get(k), f"{f}: error {k} {e2.get(k)} on 2 ranks vs {e1[k]} on 1")
    print(f"{len(SMALL)} scenes: 2 ranks gave the particles of 1 rank")


def test_three_ranks_and_restart_on_other_rank_counts(tmp):
    scene = os.path.join(INPUTS, "sod_2d.toml")
    args = ["--set", "time.snapshots=6", "--set", "initial.n_left=40", *GLOBAL]
    runs = run_on((1, 3), scene, args, tmp)
    final1 = os.path.join(runs[1], "snapshot_0006.h5")
    expect_same_particles(final1, os.path.join(runs[3], "snapshot_0006.h5"), "sod_2d: 3 ranks vs 1")
    # with parallel HDF5 the ranks wrote their own rows of each snapshot (else rank 0, gathered)
    writers = json.load(open(os.path.join(runs[3], "summary.json"))).get("snapshot_writers")
    want = "every rank (parallel HDF5)" if os.environ.get("KSPH_TEST_PARALLEL_HDF5") == "1" else "rank 0"
    expect(writers == want, f"summary.json: snapshot_writers {writers!r}, this build: {want!r}")
    for src, dst in ((3, 2), (1, 3), (3, 1)):
        mid = restart_from_copy(runs[src], 3, dst, tmp, f"restart_{src}_to_{dst}")
        if mid:
            expect_same_particles(final1, os.path.join(mid, "snapshot_0006.h5"),
                                  f"written on {src} ranks, restarted on {dst}")


def test_a_bad_state_stops_every_rank(tmp):
    out = os.path.join(tmp, "nan")
    p = ksph(2, "run", os.path.join(INPUTS, "sod_1d.toml"), "--out", out, env={"KSPH_INJECT_NAN": "40"}, cwd=tmp)
    expect(p.returncode == 1, f"exit 1 on a NaN (got {p.returncode}): {p.stderr[-600:]}")
    errors = [l for l in p.stderr.splitlines() if l.startswith("ksph: error:")]
    expect(len(errors) == 1, f"one error line from all ranks, got {len(errors)}: {errors}")
    expect(errors and "Density" in errors[0] and "last good state" in errors[0],
           f"the message names the field and the last good state: {errors}")
    summary = os.path.join(out, "summary.json")
    expect(os.path.exists(summary), "summary.json written")
    s = json.load(open(summary)) if os.path.exists(summary) else {"status": None, "ranks": None}
    expect(s["status"] == "failed" and s["ranks"] == 2, f"summary.json marks the 2-rank run failed: {s['status']}")


def test_a_failed_write_stops_every_rank(tmp):
    out = os.path.join(tmp, "full")
    p = ksph(2, "run", os.path.join(INPUTS, "sod_1d.toml"), "--out", out, env={"KSPH_FAIL_WRITE": "snapshot:3"},
             cwd=tmp)
    expect(p.returncode != 0, f"a failed write fails the run (rc {p.returncode})")
    errors = [l for l in p.stderr.splitlines() if l.startswith("ksph: error:")]
    expect(len(errors) == 1 and "No space left" in errors[0], f"one error line naming the cause: {errors}")
    expect(not os.path.exists(os.path.join(out, "snapshot_0002.h5")) and
           os.path.exists(os.path.join(out, "snapshot_0001.h5")), "the snapshots before the failure stay")


def test_individual_steps_restart_on_other_rank_counts(tmp):
    scene = os.path.join(INPUTS, "sedov_blast_3d.toml")  # individual steps with the limiter by default
    args = ["--set", "initial.n=12", "--set", "time.end=0.02", "--set", "time.snapshots=4"]
    runs = run_on((1, 2), scene, args, tmp)
    final1 = os.path.join(runs[1], "snapshot_0004.h5")
    expect_same_particles(final1, os.path.join(runs[2], "snapshot_0004.h5"), "individual steps: 2 ranks vs 1")
    s1 = json.load(open(os.path.join(runs[1], "summary.json")))["time_steps"]
    full = json.load(open(os.path.join(runs[2], "summary.json")))
    s2 = full["time_steps"]
    expect(s1["mode"] == "individual" and s1 == s2, f"the same substeps and updates on 2 ranks: {s2} vs {s1}")
    per_rank = full.get("per_rank", {})
    expect(len(per_rank.get("particles", [])) == 2 and sum(per_rank["particles"]) == full["particles"] and
           len(per_rank.get("step_seconds_outside_exchange", [])) == 2 and
           per_rank.get("work_imbalance", 9) <= 1.1 and isinstance(per_rank.get("halo_retries"), int) and
           0 <= per_rank["halo_retries"] < full["steps"], f"summary.json: how the 2 ranks shared the run: {per_rank}")
    # what one rank sends the other receives, byte for byte; both send, and both hold ghosts
    sent, got = per_rank.get("bytes_sent", []), per_rank.get("bytes_received", [])
    expect(len(sent) == 2 and len(got) == 2 and sent[0] == got[1] and sent[1] == got[0] and min(sent) > 0 and
           min(per_rank.get("messages_sent", [0])) > 0 and min(per_rank.get("ghosts_per_owned", [0])) > 0,
           f"summary.json: the ranks' communication volume: {per_rank}")
    # the time inside MPI: a part of each phase's, and the phases' part of the loop's;
    # both ranks called MPI in the loop
    mpi, waited = per_rank.get("mpi_seconds", []), per_rank.get("step_imbalance_seconds", [])
    phases, in_mpi = per_rank.get("phases", {}), per_rank.get("phases_in_mpi", {})
    expect(len(mpi) == 2 and min(mpi) > 0 and len(waited) == 2 and min(waited) >= 0 and
           set(phases) == set(in_mpi) and "exchange_seconds" in phases and
           all(len(phases[k]) == 2 and 0 <= in_mpi[k][r] <= phases[k][r] for k in phases for r in range(2)) and
           all(sum(in_mpi[k][r] for k in in_mpi) <= mpi[r] + 1e-9 for r in range(2)) and
           all(phases["exchange_seconds"][r] == per_rank["exchange_seconds"][r] for r in range(2)),
           f"summary.json: each rank's phases and time inside MPI: {per_rank}")
    mid = restart_from_copy(runs[2], 2, 3, tmp, "restart_2_to_3")
    if mid:
        expect_same_particles(final1, os.path.join(mid, "snapshot_0004.h5"), "individual steps: 2 ranks, then 3")


if __name__ == "__main__":
    main([test_every_shipped_scene_matches_one_rank, test_three_ranks_and_restart_on_other_rank_counts,
          test_a_bad_state_stops_every_rank, test_a_failed_write_stops_every_rank,
          test_individual_steps_restart_on_other_rank_counts], ONLY)
