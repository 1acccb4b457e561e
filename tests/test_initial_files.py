#!/usr/bin/env python3
"""Your own initial conditions (scene kind particles_file):

  test_every_scene_round_trips   every shipped scene written with --write-initial
                                 and run from the file ends bitwise where the
                                 built-in run ends
  test_swift_style_ics           Sod, Sedov 3D and Kelvin-Helmholtz files made the
                                 way SWIFT's makeIC.py makes them (box from 0,
                                 float32 fields, uint64 ids) match their exact or
                                 reference solutions as well as the built-in scenes
  test_bad_files                 every defective file: one line, exit 2, no output
  test_ten_million_particles     (verify) a 10^7-particle file loads within 1.3x
                                 the run's own particle storage

  /usr/bin/python3 tests/test_initial_files.py KSPH INPUTS [TEST]
"""
import json
import os
import re
import subprocess
import sys
import tomllib

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "perf"))
import kh_growth  # noqa: E402
import make_swift_ics  # noqa: E402
from cli_harness import expect, main  # noqa: E402
from shipped_scenes import SMALL  # noqa: E402

KSPH, INPUTS = sys.argv[1], sys.argv[2]
ONLY = sys.argv[3] if len(sys.argv) > 3 else None


def ksph(*args, cwd=None, env=None):
    return subprocess.run([KSPH, *args, "--kokkos-threads=2"], cwd=cwd, capture_output=True, text=True,
                          timeout=1800, env=env)


def toml_text(table, prefix=""):
    """A TOML document of nested dicts of numbers, strings, booleans and lists."""
    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)
    lines = [f"{k} = {value(v)}" for k, v in table.items() if not isinstance(v, dict)]
    out = (f"[{prefix}]\n" if prefix and lines else "") + "".join(l + "\n" for l in lines)
    for k, v in table.items():
        if isinstance(v, dict):
            out += toml_text(v, f"{prefix}.{k}" if prefix else k)
    return out


def same_particles(a, b):
    """Every /PartType0 dataset of two snapshots, bitwise; the first difference or None."""
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        if fa["Header"].attrs["Time"] != fb["Header"].attrs["Time"]:
            return "Time"
        pa, pb = fa["PartType0"], fb["PartType0"]
        if sorted(pa) != sorted(pb):
            return f"datasets {sorted(pa)} vs {sorted(pb)}"
        for k in pa:
            if not np.array_equal(pa[k][:], pb[k][:]):
                return k
    return None


def test_every_scene_round_trips(tmp):
    for f in sorted(SMALL):
        sets = SMALL[f]
        initial_sets = [s for s in sets[1::2] if s.startswith("initial.")]
        other_sets = [s for s in sets[1::2] if not s.startswith("initial.")]
        ic = os.path.join(tmp, f + ".h5")
        args = sum((["--set", s] for s in initial_sets), [])
        r = ksph("run", os.path.join(INPUTS, f), *args, "--write-initial", ic, cwd=tmp)
        expect(r.returncode == 0 and os.path.exists(ic), f"{f}: --write-initial: {r.stderr[-400:]}")
        if r.returncode != 0:
            continue
        with open(os.path.join(INPUTS, f), "rb") as fh:
            scene = tomllib.load(fh)
        check = ksph("check", os.path.join(INPUTS, f), *args, cwd=tmp)
        mode = "individual" if "time steps: individual" in check.stdout else "global"
        # the kind's own method (physics/presets.hpp, kind_method), made explicit the same way
        method = [ln.split("method: ", 1)[1].split(" (", 1)[0] for ln in check.stdout.splitlines()
                  if ln.startswith("  method: ")]
        method_sets = sum((["--set", kv.replace(" = ", "=", 1).replace('"', "")]
                           for kv in (method[0].split(", ") if method else [])), [])
        physics = dict(scene.get("physics", {}))
        physics["time_steps"] = mode  # the kind's default, made explicit
        own = {"scene": {"kind": "particles_file", "dimension": scene["scene"]["dimension"],
                         "name": "from_file"},
               "initial": {"file": ic}, "physics": physics, "time": dict(scene["time"])}
        own["time"]["snapshots"] = 1
        own["time"].pop("output_times", None)
        path = os.path.join(tmp, "from_" + f)
        open(path, "w").write(toml_text(own))
        runs = {}
        for name, scene_file, extra in [("built-in", os.path.join(INPUTS, f), args), ("file", path, method_sets)]:
            out = os.path.join(tmp, f"{name}_{f}")
            more = sum((["--set", s] for s in other_sets), []) + ["--set", "time.snapshots=1"]
            r = ksph("run", scene_file, *extra, *more, "--out", out, cwd=tmp)
            expect(r.returncode == 0, f"{f}: the {name} run: {r.stderr[-400:]}")
            runs[name] = os.path.join(out, "snapshot_0001.h5")
        if all(os.path.exists(p) for p in runs.values()):
            diff = same_particles(runs["built-in"], runs["file"])
            expect(diff is None, f"{f}: the run from its own initial file ends bitwise as the built-in one "
                                 f"(first difference: {diff})")


SCENES = {
    "sod": """[scene]\nkind = "particles_file"\ndimension = 1\n[initial]\nfile = "sod.hdf5"\n
[physics]\ngamma = 1.4\n[box]\nboundary = "wall"\n[analysis]\nsolution = "shock_tube"\n
[time]\nend = 0.2\nsnapshots = 1\n""",
    "sedov": """[scene]\nkind = "particles_file"\ndimension = 3\n[initial]\nfile = "sedov.hdf5"\n
[physics]\ntime_steps = "individual"\n[analysis]\nsolution = "sedov_blast"\n
[time]\nend = 0.1\nsnapshots = 1\n""",
    "kh": """[scene]\nkind = "particles_file"\ndimension = 2\n[initial]\nfile = "kh.hdf5"\n
[physics]\ngamma = 1.6666666666666667\n[physics.viscosity]\nbalsara = true\n[physics.conductivity]\nswitch = "sphenix"\n
[time]\nend = 1.0\nsnapshots = 10\n""",
}


def test_swift_style_ics(tmp):
    make_swift_ics.sod(os.path.join(tmp, "sod.hdf5"), 400)
    make_swift_ics.sedov(os.path.join(tmp, "sedov.hdf5"), 24)
    make_swift_ics.kh(os.path.join(tmp, "kh.hdf5"), 32)
    for k, text in SCENES.items():
        open(os.path.join(tmp, k + ".toml"), "w").write(text)
    builtin = {"sod": ("sod_1d.toml", []), "sedov": ("sedov_blast_3d.toml", []),
               "kh": ("kelvin_helmholtz_2d.toml", ["--set", "initial.n=32", "--set", "time.end=1.0",
                                                   "--set", "time.snapshots=10"])}
    out = {}
    for k in SCENES:
        for name, args in [("file", [os.path.join(tmp, k + ".toml")]),
                           ("built-in", [os.path.join(INPUTS, builtin[k][0]), *builtin[k][1]])]:
            d = os.path.join(tmp, f"{k}_{name}")
            r = ksph("run", *args, "--out", d, cwd=tmp)
            expect(r.returncode == 0, f"{k} {name}: {r.stderr[-400:]}")
            out[k, name] = d

    def errors(k, name):
        with open(os.path.join(out[k, name], "summary.json")) as f:
            return json.load(f)["errors"]
    # the same lattice in float32: as good as the built-in tube
    f, b = errors("sod", "file")["L1_rho"], errors("sod", "built-in")["L1_rho"]
    expect(f <= 1.02 * b, f"Sod from a SWIFT-style file: L1 rho {f:.4e} against the built-in {b:.4e}")
    # SWIFT's top-hat energy in the 8 central particles against ksph's kernel-weighted deposit
    f, b = errors("sedov", "file")["L1_rho_binned"], errors("sedov", "built-in")["L1_rho_binned"]
    expect(f <= 1.15 * b, f"Sedov from a SWIFT-style file: binned L1 {f:.4f} against the built-in {b:.4f}")
    rs = errors("sedov", "file")
    expect(abs(rs["shock_radius"] - rs["shock_radius_exact"]) < 0.05 * rs["shock_radius_exact"],
           f"Sedov from a file: the shock at {rs['shock_radius']:.4f} against {rs['shock_radius_exact']:.4f}")
    mf, mb = kh_growth.growth(out["kh", "file"]), kh_growth.growth(out["kh", "built-in"])
    gap = max(abs(a[1] - c[1]) for a, c in zip(mf, mb))
    expect(len(mf) == len(mb) == 11 and gap < 0.02 * max(c[1] for c in mb),
           f"KH from a SWIFT-style file: mode amplitude within 2 % of the built-in run's: {mf} vs {mb}")
    with h5py.File(os.path.join(out["sedov", "file"], "snapshot_0001.h5"), "r") as h:
        expect("Units" in h and len(h["Units"].attrs) == 5, "the file's /Units is carried into the snapshots")


def good_file(path, n=8):
    """A small valid 2D file: a 4x2 lattice in [0, 1)^2."""
    x = make_swift_ics.lattice(n, 2)
    N = len(x)
    make_swift_ics.write(path, x, np.zeros_like(x), np.full(N, 1.0 / N), np.full(N, 1.5 / n),
                         np.full(N, 1.5), [1.0, 1.0], 2)


def test_bad_files(tmp):
    scene = os.path.join(tmp, "s.toml")
    open(scene, "w").write('[scene]\nkind = "particles_file"\ndimension = 2\n[initial]\nfile = "ics.h5"\n'
                           '[time]\nend = 0.01\n')
    ics = os.path.join(tmp, "ics.h5")

    def edit(fn):
        good_file(ics)
        with h5py.File(ics, "r+") as f:
            fn(f)

    def replace(name, data):
        def fn(f):
            del f["PartType0"][name]
            f["PartType0"].create_dataset(name, data=data)
        return fn

    N = 64
    cases = {
        "not HDF5": (lambda: open(ics, "w").write("x y z\n1 2 3\n"), "not an HDF5 file"),
        "truncated": (lambda: (good_file(ics), os.truncate(ics, os.path.getsize(ics) // 2)), "ics.h5"),
        "no PartType0": (lambda: edit(lambda f: f.__delitem__("PartType0")), "no /PartType0"),
        "no Coordinates": (lambda: edit(lambda f: f["PartType0"].__delitem__("Coordinates")), "Coordinates"),
        "lengths differ": (lambda: edit(replace("Masses", np.full(N - 1, 1.0 / N))), "rows"),
        "NaN velocity": (lambda: edit(replace("Velocities", np.where(np.arange(3 * N).reshape(N, 3) == 10, np.nan, 0.0))), "Velocities"),
        "Inf position": (lambda: edit(lambda f: f["PartType0"]["Coordinates"].__setitem__((5, 0), np.inf)), "Coordinates"),
        "zero mass": (lambda: edit(lambda f: f["PartType0"]["Masses"].__setitem__(7, 0.0)), "Masses"),
        "negative h": (lambda: edit(lambda f: f["PartType0"]["SmoothingLength"].__setitem__(3, -1.0)), "SmoothingLength"),
        "negative u": (lambda: edit(lambda f: f["PartType0"]["InternalEnergy"].__setitem__(9, -2.0)), "InternalEnergy"),
        "zero density": (lambda: edit(lambda f: (f["PartType0"].__delitem__("InternalEnergy"),
                                                 f["PartType0"].create_dataset("Density", data=np.zeros(N)),
                                                 f["PartType0"].create_dataset("Pressure", data=np.ones(N)))), "Density"),
        "duplicate ids": (lambda: edit(replace("ParticleIDs", np.r_[np.arange(1, N), 5].astype("u8"))), "appears more than once"),
        "same position": (lambda: edit(lambda f: f["PartType0"]["Coordinates"].__setitem__(4, f["PartType0"]["Coordinates"][3])), "one position"),
        "dimension": (lambda: edit(lambda f: f["Header"].attrs.__setitem__("Dimension", 3)), "Dimension is 3"),
        "text dataset": (lambda: edit(replace("Masses", np.array([b"heavy"] * N))), "holds no numbers"),
        "outside a wall": (lambda: (edit(lambda f: f["PartType0"]["Coordinates"].__setitem__((2, 1), 1.5)),
                                    open(scene, "a").write('[box]\nboundary = ["periodic", "wall"]\n')),
                           "outside the box"),
    }
    base = open(scene).read()
    for name, (make, want) in cases.items():
        open(scene, "w").write(base)
        make()
        out = os.path.join(tmp, "out")
        r = ksph("run", scene, "--out", out, cwd=tmp)
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        expect(r.returncode == 2, f"{name}: exit code 2, got {r.returncode}: {r.stderr[-300:]}")
        expect(len(lines) == 1 and lines[0].startswith("ksph: error: ") and want in lines[0] and "ics.h5" in lines[0],
               f"{name}: one line naming the file and the defect ({want}): {r.stderr!r}")
        expect(not os.path.exists(out), f"{name}: nothing written")
    # a periodic axis wraps instead
    open(scene, "w").write(base)
    edit(lambda f: f["PartType0"]["Coordinates"].__setitem__((2, 1), 1.5))
    r = ksph("run", scene, "--out", os.path.join(tmp, "wrapped"), cwd=tmp)
    expect(r.returncode == 0 and "wrapped 1 coordinates" in r.stderr, f"a periodic axis wraps: {r.stderr[-300:]}")


def test_ten_million_particles(tmp):
    n = 216  # 216^3 = 1.0e7
    x = make_swift_ics.lattice(n, 3)
    N = len(x)
    path = os.path.join(tmp, "big.hdf5")
    make_swift_ics.write(path, x, np.zeros_like(x), np.full(N, 1.0 / N), np.full(N, 1.2 / n),
                         np.full(N, 1.5), [1.0, 1.0, 1.0], 3)
    del x
    scene = os.path.join(tmp, "big.toml")
    open(scene, "w").write('[scene]\nkind = "particles_file"\ndimension = 3\n[initial]\nfile = "big.hdf5"\n'
                           '[time]\nend = 0.01\n')
    p = subprocess.run(["/usr/bin/time", "-f", "PEAK_RSS_KB %M", KSPH, "check", scene, "--kokkos-threads=2"],
                       cwd=tmp, capture_output=True, text=True, timeout=3600)
    expect(p.returncode == 0, f"ksph check reads the 10^7 file: {p.stderr[-400:]}")
    rss = int(re.search(r"PEAK_RSS_KB (\d+)", p.stderr).group(1)) * 1024
    per = int(re.search(r"(\d+) bytes/particle", p.stdout).group(1))
    storage = per * N
    print(f"10^7 particles: peak RSS {rss / 2**20:.0f} MiB, particle storage {storage / 2**20:.0f} MiB "
          f"({rss / storage:.3f}x)")
    expect(rss < 1.3 * storage, f"peak memory {rss / storage:.3f}x the particle storage (< 1.3x)")
    os.remove(path)


if __name__ == "__main__":
    main([test_every_scene_round_trips, test_swift_style_ics, test_bad_files, test_ten_million_particles], ONLY)
