#!/usr/bin/env python3
"""Output that survives a full disk. Writes fail on purpose (KSPH_FAIL_WRITE,
io/output_file.hpp: the n-th write of one kind fails with ENOSPC after its
temporary file was partly written) and, when the test runs as root, on a real
600 KiB tmpfs. Each case checks: exit status 1 (no crash), one error line that
names the file and says "No space left on device", no temporary file left,
every snapshot under a final name readable, snapshots.xmf the last complete
list (only complete snapshots), and a restart from the last snapshot works.

    test_output_failures.py KSPH_BINARY INPUTS_DIR [TEST_NAME]
"""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
from cli_harness import expect, main

KSPH, INPUTS = sys.argv[1], sys.argv[2]
ONLY = sys.argv[3] if len(sys.argv) > 3 else None
SOD = os.path.join(INPUTS, "sod_1d.toml")
SETS = ["--set", "time.snapshots=4"]  # 5 snapshots: t = 0, 0.05, ..., 0.2


def ksph(*args, fail=None):
    env = dict(os.environ)
    env.pop("KSPH_FAIL_WRITE", None)
    if fail:
        env["KSPH_FAIL_WRITE"] = fail
    return subprocess.run([KSPH, *args, "--kokkos-threads=2"], capture_output=True, text=True, timeout=600, env=env)


def snapshots(out):
    return sorted(f for f in os.listdir(out) if f.startswith("snapshot_") and f.endswith(".h5"))


def xdmf_files(out):
    root = ET.parse(os.path.join(out, "snapshots.xmf")).getroot()
    return [g.get("Name") for g in root.findall(".//Grid[@GridType='Uniform']")]


def expect_clean_failure(r, out, file, what):
    """Exit 1, one error line naming `file` and the cause, nothing half-written."""
    expect(r.returncode == 1, f"{what}: exit status 1 (got {r.returncode}): {r.stderr[-800:]}")
    errors = [l for l in r.stderr.splitlines() if "error" in l.lower()]
    expect(len(errors) == 1, f"{what}: one error line, got {errors}")
    if errors:
        expect(file in errors[0] and "No space left on device" in errors[0],
               f"{what}: the line names {file} and the cause: {errors[0]}")
    left = [f for f in os.listdir(out) if f.endswith(".tmp")]
    expect(not left, f"{what}: no temporary file left behind: {left}")
    for f in snapshots(out):
        try:
            with h5py.File(os.path.join(out, f), "r") as h:
                expect(h["PartType0/Density"].shape[0] > 0, f"{what}: {f} holds particles")
        except OSError as e:
            expect(False, f"{what}: {f} under a final name is readable: {e}")


def test_first_snapshot_fails(tmp):
    out = os.path.join(tmp, "run")
    r = ksph("run", SOD, "--out", out, *SETS, fail="snapshot:1")
    expect_clean_failure(r, out, "snapshot_0000.h5", "first snapshot")
    expect(snapshots(out) == [], f"no snapshot under a final name: {snapshots(out)}")
    expect(not os.path.exists(os.path.join(out, "snapshots.xmf")), "no XDMF file lists a snapshot that failed")
    expect(not os.path.exists(os.path.join(out, "summary.json")), "no summary of a run that failed")


def test_later_snapshot_fails_and_restart_goes_on(tmp):
    out = os.path.join(tmp, "run")
    r = ksph("run", SOD, "--out", out, *SETS, fail="snapshot:3")
    expect_clean_failure(r, out, "snapshot_0002.h5", "third snapshot")
    expect(snapshots(out) == ["snapshot_0000.h5", "snapshot_0001.h5"], f"the two before stay: {snapshots(out)}")
    expect(xdmf_files(out) == ["snapshot_0000.h5", "snapshot_0001.h5"], f"XDMF lists them: {xdmf_files(out)}")
    r = ksph("run", "--restart", os.path.join(out, "snapshot_0001.h5"))
    expect(r.returncode == 0, f"restart from the last complete snapshot: {r.stderr[-800:]}")
    expect(len(snapshots(out)) == 5 and len(xdmf_files(out)) == 5, "the restarted run completes the series")
    # and matches a run that never failed, bit for bit
    ref = os.path.join(tmp, "ref")
    r = ksph("run", SOD, "--out", ref, *SETS)
    with h5py.File(os.path.join(out, "snapshot_0004.h5"), "r") as a, h5py.File(
            os.path.join(ref, "snapshot_0004.h5"), "r") as b:
        same = all((a["PartType0"][k][()] == b["PartType0"][k][()]).all() for k in b["PartType0"])
    expect(same, "the restarted run ends bitwise where an undisturbed run ends")


def test_xdmf_fails(tmp):
    out = os.path.join(tmp, "run")
    r = ksph("run", SOD, "--out", out, *SETS, fail="xdmf:2")
    expect_clean_failure(r, out, "snapshots.xmf", "second XDMF write")
    expect(xdmf_files(out) == ["snapshot_0000.h5"], f"snapshots.xmf is the previous complete list: {xdmf_files(out)}")


def test_summary_fails(tmp):
    out = os.path.join(tmp, "run")
    r = ksph("run", SOD, "--out", out, *SETS, fail="summary:1")
    expect_clean_failure(r, out, "summary.json", "summary")
    expect(not os.path.exists(os.path.join(out, "summary.json")), "no half-written summary.json")
    expect(len(snapshots(out)) == 5 and len(xdmf_files(out)) == 5, "the snapshots and their list are complete")


def test_diagnostics_fails(tmp):
    out = os.path.join(tmp, "run")
    r = ksph("run", SOD, "--out", out, *SETS, "--set", "output.diagnostics_every=1", fail="diagnostics:20")
    expect_clean_failure(r, out, "diagnostics.csv", "diagnostics row")
    rows = open(os.path.join(out, "diagnostics.csv")).read().splitlines()
    expect(len(rows) == 20 and all(len(l.split(",")) == len(rows[0].split(",")) for l in rows),
           f"diagnostics.csv holds the header and the 19 rows before, each whole ({len(rows)} lines)")


def test_real_full_disk(tmp):
    """A real 600 KiB tmpfs: the issue's case (Sod, 4500 particles, 11 snapshots: the first
    snapshot does not fit) and a smaller run (1125 particles) that fills the disk part way."""
    if os.geteuid() != 0:
        print("skipped: a real tmpfs needs root")
        return
    disk = os.path.join(tmp, "disk")
    os.makedirs(disk)
    m = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=600k", "tmpfs", disk], capture_output=True, text=True)
    if m.returncode != 0:
        print("skipped: cannot mount a tmpfs here:", m.stderr.strip())
        return
    try:
        for n_left, name in [(4000, "issue"), (1000, "part_way")]:
            out = os.path.join(disk, name)
            r = ksph("run", SOD, "--set", f"initial.n_left={n_left}", "--set", "time.snapshots=10", "--out", out)
            expect_clean_failure(r, out, "snapshot_", f"full tmpfs ({name})")
            snaps = snapshots(out)
            if os.path.exists(os.path.join(out, "snapshots.xmf")):
                expect(xdmf_files(out) == snaps, f"XDMF lists exactly the complete snapshots: {xdmf_files(out)} vs {snaps}")
            if name == "issue":
                subprocess.run(["rm", "-rf", out])
                continue
            expect(len(snaps) >= 2, f"the snapshots that fitted are there: {snaps}")
            if snaps:  # restart from the last complete one, into a folder with room
                more = os.path.join(tmp, "more")
                os.makedirs(more)
                subprocess.run(["cp", os.path.join(out, snaps[-1]), more], check=True)
                r = ksph("run", "--restart", os.path.join(more, snaps[-1]))
                expect(r.returncode == 0, f"restart from the last snapshot on the full disk: {r.stderr[-800:]}")
                expect("snapshot_0010.h5" in snapshots(more), "the restarted run completes the series")
    finally:
        subprocess.run(["umount", disk])


TESTS = [test_first_snapshot_fails, test_later_snapshot_fails_and_restart_goes_on, test_xdmf_fails,
         test_summary_fails, test_diagnostics_fails, test_real_full_disk]

if __name__ == "__main__":
    main(TESTS, ONLY)
