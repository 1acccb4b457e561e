"""What the end-to-end test scripts share: `expect` records a failed check
and goes on, `expect_bitwise_equal` holds two snapshots' particles to the same
bits, `main` runs the named test (or all of them), each in a fresh temporary
folder, and exits non-zero if any check failed."""
import sys
import tempfile

import h5py
import numpy as np

FAILURES = []


def expect(cond, msg):
    if not cond:
        FAILURES.append(msg)
        print("FAIL:", msg)


def snapshot_datasets(path, by_id=False):
    """Every /PartType0 dataset and the time; by_id: rows in ParticleIDs order
    (snapshots written on several ranks hold them rank after rank)."""
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        order = np.argsort(g["ParticleIDs"][:], kind="stable") if by_id else slice(None)
        return {k: g[k][:][order] for k in g}, float(np.ravel(f["Header"].attrs["Time"])[0])


def expect_bitwise_equal(a, b, what, by_id=False):
    da, ta = snapshot_datasets(a, by_id)
    db, tb = snapshot_datasets(b, by_id)
    expect(ta == tb, f"{what}: same time {ta} vs {tb}")
    expect(set(da) == set(db), f"{what}: same datasets")
    for k in da.keys() & db.keys():
        expect(da[k].shape == db[k].shape and np.array_equal(da[k].view(np.uint8), db[k].view(np.uint8)),
               f"{what}: {k} bitwise equal")


def main(tests, only=None):
    ran = 0
    for t in tests:
        if only and t.__name__ != only:
            continue
        before = len(FAILURES)
        with tempfile.TemporaryDirectory() as tmp:
            t(tmp)
        ran += 1
        print(("ok  " if len(FAILURES) == before else "FAIL") + " " + t.__name__)
    if ran == 0:
        print("no test named", only)
        sys.exit(1)
    sys.exit(1 if FAILURES else 0)
