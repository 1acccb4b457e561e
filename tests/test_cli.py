#!/usr/bin/env python3
"""End-to-end tests of the ksph program: scene validation, output layout
(HDF5 snapshots, XDMF, diagnostics.csv, summary.json), bitwise restart
(also after kill -9, and under individual steps with 1 or 2 threads), every shipped scene at a small size, and the two real
clients (ParaView's pvbatch, yt) when they are installed.

    test_cli.py KSPH_BINARY INPUTS_DIR [TEST_NAME]
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import h5py
import numpy as np
from cli_harness import expect, expect_bitwise_equal, main
from shipped_scenes import SMALL

KSPH, INPUTS = sys.argv[1], sys.argv[2]
ONLY = sys.argv[3] if len(sys.argv) > 3 else None


def ksph(*args, cwd=None):
    return subprocess.run([KSPH, *args, "--kokkos-threads=2"], cwd=cwd, capture_output=True, text=True, timeout=600)


def test_check_every_shipped_scene(tmp):
    for f in sorted(os.listdir(INPUTS)):
        r = ksph("check", os.path.join(INPUTS, f), cwd=tmp)
        expect(r.returncode == 0, f"ksph check {f}: rc {r.returncode}: {r.stderr}")
        expect(": ok:" in r.stdout, f"ksph check {f} says ok: {r.stdout}")
    expect(not os.path.exists(os.path.join(tmp, "runs")), "ksph check writes nothing")


def test_bad_input_is_one_clear_line_and_no_output(tmp):
    bad = os.path.join(tmp, "bad.toml")
    src = open(os.path.join(INPUTS, "sod_1d.toml")).read()
    cases = {
        "typo": (src.replace("gamma = 1.4", "gama = 1.4"), "did you mean 'physics.gamma'"),
        "type": (src.replace("n_left = 400", 'n_left = "many"'), "expected an integer"),
        "gamma": (src.replace("gamma = 1.4", "gamma = 0.9"), "expected a number > 1"),
        "ratio": (src.replace("gamma = 1.4", 'gamma = 1.4\ntime_steps = "individual"\ntime_step_limiter_ratio = 3'),
                  "expected 2, 4 or 8"),
        "ratio_on_global_steps": (src.replace("gamma = 1.4", 'gamma = 1.4\ntime_step_limiter_ratio = 2'),
                                  "'physics.time_step_limiter_ratio': applies only with physics.time_steps"),
        "truncated": (src[: src.index("right")] + "right = { rho = 0.1", "TOML syntax error"),
        "junk": (None, "not a text file"),
    }
    for name, (text, want) in cases.items():
        if text is None:
            open(bad, "wb").write(bytes(range(256)))
        else:
            open(bad, "w").write(text)
        out = os.path.join(tmp, "out_" + name)
        r = ksph("run", bad, "--out", out, cwd=tmp)
        expect(r.returncode == 2, f"{name}: exit code 2, got {r.returncode}")
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        expect(len(lines) == 1 and lines[0].startswith("ksph: error: ") and want in lines[0],
               f"{name}: one line naming the problem ({want}), got {r.stderr!r}")
        expect(bad in r.stderr, f"{name}: the error names the file: {r.stderr!r}")
        expect(not os.path.exists(out), f"{name}: nothing is written for a bad scene")
    r = ksph("--help", cwd=tmp)
    expect(r.returncode == 0 and "Usage: ksph" in r.stdout and "Kokkos command line" not in r.stdout,
           f"ksph --help shows ksph's help: {r.stdout[:200]!r}")
    r = ksph("frobnicate", cwd=tmp)
    expect(r.returncode == 2, f"an unknown subcommand exits 2, got {r.returncode}")
    r = ksph("run", os.path.join(INPUTS, "sod_1d.toml"), "--out", "/proc/ksph-not-writable", cwd=tmp)
    expect(r.returncode == 2 and "not writable" in r.stderr, f"unwritable output folder: {r.stderr!r}")


def run_small_sod(tmp, out, *extra):
    return ksph("run", os.path.join(INPUTS, "sod_1d.toml"), "--out", out, "--set", "initial.n_left=100", *extra,
                cwd=tmp)


def test_snapshot_layout(tmp):
    out = os.path.join(tmp, "sod")
    r = run_small_sod(tmp, out)
    expect(r.returncode == 0, f"sod run: {r.stderr}")
    snaps = sorted(f for f in os.listdir(out) if f.startswith("snapshot_"))
    expect(snaps == [f"snapshot_{k:04d}.h5" for k in range(5)], f"5 snapshots: {snaps}")
    with h5py.File(os.path.join(out, "snapshot_0004.h5"), "r") as f:
        h = f["Header"].attrs
        n = int(h["NumPart_Total"][0])
        expect(n == 113, f"113 particles, got {n}")
        expect(abs(h["Time"][0] - 0.2) < 1e-14, "Time")
        expect(list(h["BoxSize"]) == [1.0, 1.0, 1.0] and h["Dimension"][0] == 1, "BoxSize and Dimension")
        expect(len(h["NumPart_ThisFile"]) == 6 and list(h["NumPart_ThisFile"][1:]) == [0] * 5, "NumPart_ThisFile")
        expect(list(h["MassTable"]) == [0.0] * 6, "MassTable")
        expect(h["NumFilesPerSnapshot"][0] == 1 and h["Redshift"][0] == 0.0, "NumFilesPerSnapshot, Redshift")
        expect("kind = \"shock_tube\"" in h["Scene"].decode() if isinstance(h["Scene"], bytes) else
               "kind = \"shock_tube\"" in str(h["Scene"]), "the scene text is in the snapshot")
        p = f["PartType0"]
        for name in ["Coordinates", "Velocities"]:
            expect(p[name].shape == (n, 3), f"{name} is N x 3")
        expect(np.all(p["Coordinates"][:, 1:] == 0.0), "zeros in unused dimensions")
        for name in ["Masses", "Density", "InternalEnergy", "Pressure", "SmoothingLength", "ViscosityAlpha"]:
            expect(name in p and p[name].shape == (n,), f"{name} present, N")
        expect("Entropy" not in p, "an energy-formulation run has no Entropy field")
        expect(p["ParticleIDs"].dtype == np.uint64 and len(set(p["ParticleIDs"][:])) == n, "unique uint64 ids")
        rho, u, P = p["Density"][:], p["InternalEnergy"][:], p["Pressure"][:]
        expect(np.allclose(P, 0.4 * rho * u, rtol=1e-12), "P = (gamma-1) rho u in the snapshot")
    root = ET.parse(os.path.join(out, "snapshots.xmf")).getroot()
    grids = root.findall(".//Grid[@GridType='Uniform']")
    expect(len(grids) == 5, f"snapshots.xmf lists 5 snapshots, got {len(grids)}")
    times = [float(g.find("Time").get("Value")) for g in grids]
    expect(np.allclose(times, [0.0, 0.05, 0.1, 0.15, 0.2], rtol=0, atol=1e-15), f"xmf times {times}")
    names = {a.get("Name") for a in grids[0].findall("Attribute")}
    expect({"Density", "Pressure", "Velocities", "InternalEnergy", "SmoothingLength"} <= names, f"xmf fields {names}")
    header = open(os.path.join(out, "diagnostics.csv")).readline().strip().split(",")
    for col in ["time", "dt", "kinetic", "thermal", "total", "momentum_x", "mass", "h_min", "h_max",
                "neighbors_min", "neighbors_max", "h_unconverged"]:
        expect(col in header, f"diagnostics.csv has {col}")
    s = json.load(open(os.path.join(out, "summary.json")))
    for key in ["scene", "dimension", "particles", "steps", "wall_seconds", "particle_steps_per_second", "backend",
                "threads", "active_terms", "bytes_per_particle", "conservation", "errors"]:
        expect(key in s, f"summary.json has {key}")
    expect(0 < s["errors"]["L1_rho"] < 0.02, f"summary L1_rho {s['errors'].get('L1_rho')}")
    expect(not [f for f in os.listdir(out) if f.endswith(".tmp")], "no temporary files left")


def restart_from_copy(tmp, full, k, last, what):
    """Copies snapshots 0..k of run `full` into a new folder, restarts from k
    there, and requires the restarted run's snapshot `last` to equal full's bitwise."""
    mid = os.path.join(tmp, f"from_{k}")
    os.makedirs(mid)
    for j in range(k + 1):
        shutil.copy(os.path.join(full, f"snapshot_{j:04d}.h5"), mid)
    r = ksph("run", "--restart", os.path.join(mid, f"snapshot_{k:04d}.h5"), cwd=tmp)
    expect(r.returncode == 0, f"{what}: {r.stderr}")
    expect_bitwise_equal(os.path.join(full, f"snapshot_{last:04d}.h5"), os.path.join(mid, f"snapshot_{last:04d}.h5"),
                         what)


def test_restart_is_bitwise(tmp):
    args = ["--set", "time.snapshots=12"]
    scene = os.path.join(INPUTS, "sod_2d.toml")
    full = os.path.join(tmp, "full")
    r = ksph("run", scene, "--out", full, *args, cwd=tmp)
    expect(r.returncode == 0, f"full run: {r.stderr}")
    final = os.path.join(full, "snapshot_0012.h5")
    restart_from_copy(tmp, full, 5, 12, "restart from snapshot 5")
    # kill -9 mid-run, then restart from the newest snapshot on disk
    killed = os.path.join(tmp, "killed")
    p = subprocess.Popen([KSPH, "run", scene, "--out", killed, *args, "--kokkos-threads=2"], cwd=tmp,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and not os.path.exists(os.path.join(killed, "snapshot_0003.h5")):
        time.sleep(0.002)
    p.send_signal(signal.SIGKILL)
    p.wait()
    snaps = sorted(f for f in os.listdir(killed) if f.startswith("snapshot_") and f.endswith(".h5"))
    for f in snaps:
        with h5py.File(os.path.join(killed, f), "r") as h:  # no truncated file under a final name
            expect("PartType0" in h, f"{f} is complete")
    expect(len(snaps) < 13, f"the run was killed before its end ({len(snaps)} snapshots)")
    r = ksph("run", "--restart", os.path.join(killed, snaps[-1]), cwd=tmp)
    expect(r.returncode == 0, f"restart after kill -9: {r.stderr}")
    expect_bitwise_equal(final, os.path.join(killed, "snapshot_0012.h5"), "restart after kill -9")
    grids = ET.parse(os.path.join(killed, "snapshots.xmf")).getroot().findall(".//Grid[@GridType='Uniform']")
    expect(len(grids) == 13, f"the restarted series lists all 13 snapshots, got {len(grids)}")


def test_individual_steps_are_bitwise(tmp):
    # Individual steps: a restart from a synchronised snapshot ends bitwise where
    # the undisturbed run ends, and 1 and 2 threads give the same bits (the
    # limiter's wake-ups, the active lists and the bins do not depend on them).
    scene = os.path.join(INPUTS, "sedov_blast_3d.toml")
    args = ["--set", "initial.n=14", "--set", "time.snapshots=4", "--set", "physics.time_steps=individual"]
    full = os.path.join(tmp, "full")
    r = ksph("run", scene, "--out", full, *args, cwd=tmp)
    expect(r.returncode == 0, f"full run: {r.stderr}")
    final = os.path.join(full, "snapshot_0004.h5")
    with open(os.path.join(full, "summary.json")) as f:
        ts = json.load(f)["time_steps"]
    expect(ts["mode"] == "individual" and ts["update_speedup"] > 1.5,
           f"individual steps update fewer particles than all-active steps: {ts}")
    expect(sum(ts["particle_steps_per_bin"]) == ts["particle_updates"], "every update is one completed step")
    with h5py.File(final, "r") as h:
        expect("TimeBin" in h["PartType0"] and "TimeStep" in h["PartType0"], "the bins are part of the snapshot")
    restart_from_copy(tmp, full, 2, 4, "individual steps, restart from snapshot 2")
    one = os.path.join(tmp, "one")
    r = subprocess.run([KSPH, "run", scene, "--out", one, *args, "--kokkos-threads=1"], cwd=tmp,
                       capture_output=True, text=True, timeout=600)
    expect(r.returncode == 0, f"1-thread run: {r.stderr}")
    expect_bitwise_equal(final, os.path.join(one, "snapshot_0004.h5"), "individual steps, 1 vs 2 threads")


def test_unstable_run_stops_with_the_last_good_state(tmp):
    # a fixed step 10x too long: the state goes bad within a few steps
    out = os.path.join(tmp, "bad")
    r = ksph("run", os.path.join(INPUTS, "sod_1d.toml"), "--set", "physics.dt=0.01", "--out", out, cwd=tmp)
    expect(r.returncode == 1, f"an unstable run exits 1, got {r.returncode}: {r.stderr}")
    err = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
    expect("the run failed at step" in err and "particle id" in err and "expected finite" in err,
           f"the error names the step, the particle and the field: {err}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    expect(summary.get("status") == "failed", f"summary.json says failed: {summary.get('status')}")
    failure = summary.get("failure", {})
    for key in ("step", "time", "particle_id", "field", "last_good_snapshot"):
        expect(key in failure, f"summary.json failure has {key}: {failure}")
    good = failure.get("last_good_snapshot", "")
    expect(os.path.exists(good), f"the last good state is written: {good}")
    if os.path.exists(good):
        with h5py.File(good, "r") as h:
            t = float(h["Header"].attrs["Time"])
            fields = {k: h["PartType0"][k][:] for k in ("Coordinates", "Velocities", "Density", "InternalEnergy")}
        expect(abs(t - failure.get("last_good_time", -1)) < 1e-12 and t < failure.get("time", 0),
               f"the last good state is from before the failure: {t} vs {failure}")
        for k, v in fields.items():
            expect(np.all(np.isfinite(v)), f"the last good state's {k} is finite")
        grids = ET.parse(os.path.join(out, "snapshots.xmf")).getroot().findall(".//Grid[@GridType='Uniform']")
        expect(len(grids) == len([f for f in os.listdir(out) if f.endswith(".h5")]),
               "snapshots.xmf lists the last good state")
    # a failure whose last good state is sound (a NaN injected at 3/4 of the run,
    # after its middle snapshot): the restart from it ends bitwise where an
    # undisturbed run ends
    # (a checkpoint at every step: output.last_good_seconds = 0)
    args = ["--set", "time.end=0.05", "--set", "time.snapshots=2", "--set", "output.last_good_seconds=0"]
    full = os.path.join(tmp, "full")
    r = ksph("run", os.path.join(INPUTS, "sod_1d.toml"), "--out", full, *args, cwd=tmp)
    expect(r.returncode == 0, f"undisturbed run: {r.stderr[-300:]}")
    with open(os.path.join(full, "summary.json")) as f:
        nan_step = 3 * json.load(f)["steps"] // 4
    hurt = os.path.join(tmp, "hurt")
    env = dict(os.environ, KSPH_INJECT_NAN=str(nan_step))
    r = subprocess.run([KSPH, "run", os.path.join(INPUTS, "sod_1d.toml"), "--out", hurt, *args, "--kokkos-threads=2"],
                       cwd=tmp, capture_output=True, text=True, timeout=600, env=env)
    expect(r.returncode == 1 and f"step {nan_step}," in r.stderr and "Density is nan" in r.stderr,
           f"the injected NaN is found at step {nan_step} and named: {r.stderr[-400:]}")
    with open(os.path.join(hurt, "summary.json")) as f:
        good = json.load(f).get("failure", {}).get("last_good_snapshot", "")
    expect(good.endswith("snapshot_0002.h5"), f"the last good state is the next snapshot: {good}")
    with h5py.File(good, "r") as h:
        expect(np.all(np.isfinite(h["PartType0"]["Density"][:])), "the last good state has no NaN")
    if os.path.exists(good):
        r = ksph("run", "--restart", good, cwd=tmp)
        expect(r.returncode == 0, f"restart from the last good state: {r.stderr[-400:]}")
        expect_bitwise_equal(os.path.join(full, "snapshot_0002.h5"), os.path.join(hurt, "snapshot_0003.h5"),
                             "restart from the last good state")
    # a stable run says so
    ok = os.path.join(tmp, "ok")
    r = ksph("run", os.path.join(INPUTS, "sod_1d.toml"), "--set", "time.end=0.01", "--out", ok, cwd=tmp)
    with open(os.path.join(ok, "summary.json")) as f:
        expect(json.load(f).get("status") == "completed", "a finished run is marked completed")




def test_every_shipped_scene_runs(tmp):
    shipped = sorted(os.listdir(INPUTS))
    expect(sorted(SMALL) == shipped, f"every shipped scene has a small-size run here: {shipped}")
    for f in shipped:
        out = os.path.join(tmp, "scene_" + f)
        r = ksph("run", os.path.join(INPUTS, f), "--out", out, *SMALL.get(f, []), cwd=tmp)
        expect(r.returncode == 0, f"{f}: rc {r.returncode}: {r.stderr[-500:]}")
        if r.returncode == 0:
            s = json.load(open(os.path.join(out, "summary.json")))
            expect(s["steps"] > 0 and s["conservation"]["mass_final"] == s["conservation"]["mass_initial"],
                   f"{f}: ran and kept its mass")
            expect(s["conservation"]["max_unconverged_h"] == 0, f"{f}: h converged everywhere")


def test_paraview_and_yt_open_the_output(tmp):
    out = os.path.join(tmp, "clients")
    r = run_small_sod(tmp, out)
    expect(r.returncode == 0, "run for the clients")
    pvbatch = shutil.which("pvbatch")
    if pvbatch:
        script = os.path.join(tmp, "pv.py")
        open(script, "w").write(
            "from paraview.simple import *\n"
            f"r = XDMFReader(FileNames=['{out}/snapshots.xmf'])\n"
            "r.UpdatePipelineInformation()\n"
            "print('TIMES', len(r.TimestepValues))\n"
            "r.UpdatePipeline(0.2)\n"
            "print('ARRAYS', sorted(r.PointData.keys()))\n")
        p = subprocess.run([pvbatch, script], capture_output=True, text=True, timeout=300)
        expect("TIMES 5" in p.stdout and "Density" in p.stdout, f"pvbatch reads the series: {p.stdout} {p.stderr[-300:]}")
    else:
        print("skipped: pvbatch not installed (apt-get install paraview)")
    try:
        import yt  # noqa: F401
        ds = yt.load(os.path.join(out, "snapshot_0004.h5"), bounding_box=[[0, 1], [0, 1], [0, 1]])
        dens = ds.all_data()[("PartType0", "Density")]
        expect(len(dens) == 113, "yt reads the density of every particle")
    except ImportError:
        print("skipped: yt not installed (apt-get install python3-yt)")


TESTS = [test_check_every_shipped_scene, test_bad_input_is_one_clear_line_and_no_output, test_snapshot_layout,
         test_restart_is_bitwise, test_individual_steps_are_bitwise, test_unstable_run_stops_with_the_last_good_state, test_every_shipped_scene_runs,
         test_paraview_and_yt_open_the_output]

if __name__ == "__main__":
    main(TESTS, ONLY)
