#!/usr/bin/env python3
"""Error against run time: resolution ladders per problem and method.

    /usr/bin/python3 perf/run_accuracy.py KSPH OUT_DIR [--quick] [PROBLEM...]
    /usr/bin/python3 perf/run_accuracy.py - OUT_DIR --replot [PROBLEM...]   (figures from the CSVs)

Runs `ksph run` on the shipped scenes at several resolutions and methods,
reads each run's error (summary.json) and wall seconds of the step loop, and
writes OUT_DIR/accuracy_<problem>.csv and accuracy_<problem>.png (log-log,
error against wall seconds, one line per method, the fitted order against
resolution in the legend). perf/run_accuracy.sh is the command.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import kh_growth  # noqa: E402

args = [a for a in sys.argv[1:] if not a.startswith("--")]
KSPH, OUT = args[0], args[1]
ONLY = set(args[2:])
QUICK = "--quick" in sys.argv
REPLOT = "--replot" in sys.argv
INPUTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "inputs")

# SWIFT 2025 (gadget2 = classic, sphenix = modern) on this machine, one core, L1 of rho
# over 0.6 < x < 1.4 of its sodShock 1D example: (wall seconds, L1) at 900 ... 7200 particles.
SWIFT_SOD = {
    "SWIFT classic (gadget2)": [(0.75, 2.37e-3), (1.7, 1.21e-3), (4.8, 1.13e-3), (20.0, 1.42e-3)],
    "SWIFT modern (sphenix)": [(1.1, 3.27e-3), (4.1, 1.87e-3), (14.0, 1.10e-3), (56.0, 7.58e-4)],
}

SEED_1D = ["physics.formulation=entropy", "physics.kernel=cubic", "physics.smoothing=fixed",
           "physics.viscosity.form=classic", "physics.viscosity.alpha=1", "physics.viscosity.beta=2"]


CONST_COND = ["physics.conductivity.enabled=true", "physics.conductivity.switch=none"]
SPHENIX_COND = ["physics.conductivity.enabled=true", "physics.conductivity.switch=sphenix"]


def seed_1d(h):
    return SEED_1D + [f"physics.h={h}"]


# problem -> scene, threads, resolution key, resolutions, error(summary, run_dir), error label,
#            methods {name: extra sets or a function of the resolution}, dimension
def sod_right_dx(n_left, length_left, length_right):
    return length_right / (n_left / 8.0)


PROBLEMS = {
    "sod": dict(scene="sod_1d.toml", threads=1, key="initial.n_left", dim=1,
                res=[200, 400, 800, 1600, 3200], quick=[200, 400, 800],
                error=lambda s, d: s["errors"]["L1_rho"], label="L1 of rho over 0.1 < x < 0.9",
                methods={"default (no conductivity in shock tubes)": [],
                         "seed (fixed h, entropy, classic viscosity)":
                         lambda n: seed_1d(1.2 * sod_right_dx(n, 0.5, 0.5)),
                         "constant conductivity": CONST_COND,
                         "SPHENIX conductivity switch": SPHENIX_COND,
                         "no switch (alpha = 1)": ["physics.viscosity.switch=none"],
                         "quintic": ["physics.kernel=quintic"]}),
    "swift_sod": dict(scene="sod_1d_swift.toml", threads=1, key="initial.n_left", dim=1,
                      res=[200, 400, 800, 1600, 3200, 6400, 12800], quick=[200, 800],
                      error=lambda s, d: s["errors"]["L1_rho"], label="L1 of rho over 0.6 < x < 1.4",
                      methods={"default (no conductivity in shock tubes)": [], "constant conductivity": CONST_COND,
                               "SPHENIX conductivity switch": SPHENIX_COND,
                               "quintic": ["physics.kernel=quintic"]}),
    "gresho": dict(scene="gresho_vortex_2d.toml", threads=2, key="initial.n", dim=2,
                   res=[32, 64, 128], quick=[32, 64],
                   error=lambda s, d: s["errors"]["L1_vphi"], label="L1 of v_phi at t = 1",
                   methods={"default (IAD)": [], "kernel gradient": ["physics.gradient=kernel"],
                            "no Balsara": ["physics.viscosity.balsara=false"]}),
    "sedov_3d": dict(scene="sedov_blast_3d.toml", threads=2, key="initial.n", dim=3,
                     res=[16, 24, 32, 48], quick=[16, 24],
                     error=lambda s, d: s["errors"]["L1_rho_binned"],
                     label="L1 of rho against Sedov-Taylor (64 radial bins to 1.25 R), t = 0.1",
                     methods={"default (cubic, eta 1.1272, SPHENIX conductivity switch, CFL 0.4, limiter ratio 2)": [],
                              "last default (CFL 0.3, limiter ratio 4)":
                              ["physics.cfl=0.3", "physics.time_step_limiter_ratio=4"],
                              "old default (Wendland C4, eta 1.5, constant conductivity)":
                              ["physics.kernel=wendland_c4", "physics.eta=1.5", "physics.conductivity.switch=none",
                               "physics.cfl=0.3", "physics.time_step_limiter_ratio=4"],
                              "global steps": ["physics.time_steps=global"],
                              "no conductivity": ["physics.conductivity.enabled=false"],
                              "Cullen-Dehnen viscosity switch": ["physics.viscosity.switch=cullen_dehnen"]}),
    "noh_2d": dict(scene="noh_2d.toml", threads=2, key="initial.n", dim=2,
                   res=[16, 32, 64], quick=[16, 32],
                   error=lambda s, d: s["errors"]["L1_rho"] / 16.0, label="L1 of rho / 16 (exact plateau)",
                   methods={"default (IAD, constant conductivity)": [], "kernel gradient": ["physics.gradient=kernel"],
                            "no conductivity": ["physics.conductivity.enabled=false"],
                            "SPHENIX conductivity switch": ["physics.conductivity.switch=sphenix"]}),
    "kelvin_helmholtz": dict(scene="kelvin_helmholtz_2d.toml", threads=2, key="initial.n", dim=2,
                             res=[32, 64, 128], quick=[32, 64], ref=256,
                             error=None, label="|M(t) - M_ref(t)| mean over t <= 1.5 (ref: 256^2, default method)",
                             methods={"default (IAD, SPHENIX conductivity switch)": [],
                                      "constant conductivity": ["physics.conductivity.switch=none"],
                                      "kernel gradient": ["physics.gradient=kernel"]}),
}


def run(tmp, scene, threads, sets):
    out = tempfile.mkdtemp(dir=tmp)
    cmd = [KSPH, "run", os.path.join(INPUTS, scene), "--out", out, f"--kokkos-threads={threads}",
           "--set", "output.diagnostics_every=100000"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed: {p.stderr[-500:]}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f), out


def fit(xs, ys):
    """Least-squares slope of log y against log x."""
    if len(xs) < 2:
        return float("nan")
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def kh_error(ref, run_dir):
    m = kh_growth.growth(run_dir)
    return sum(abs(a[1] - b[1]) for a, b in zip(m, ref)) / len(m)


def ladder(name, p, tmp):
    rows = []
    ref = None
    if name == "kelvin_helmholtz":
        _, ref_dir = run(tmp, p["scene"], p["threads"], [f"{p['key']}={p['ref'] if not QUICK else 128}"])
        ref = kh_growth.growth(ref_dir)
        with open(os.path.join(OUT, "kh_growth.csv"), "w") as f:
            f.write("time,M_ref\n" + "".join(f"{t:.4f},{m:.5f}\n" for t, m in ref))
    for method, extra in p["methods"].items():
        for n in (p["quick"] if QUICK else p["res"]):
            sets = [f"{p['key']}={n}"] + (extra(n) if callable(extra) else extra)
            s, d = run(tmp, p["scene"], p["threads"], sets)
            err = kh_error(ref, d) if ref is not None else p["error"](s, d)
            rows.append((method, n, s["particles"], s["steps"], s["wall_seconds"], err))
            print(f"{name:17s} {method:42s} {n:6d} {s['particles']:8d} {s['wall_seconds']:8.2f} s  {err:.4e}",
                  flush=True)
    return rows


def write(name, p, rows):
    with open(os.path.join(OUT, f"accuracy_{name}.csv"), "w") as f:
        f.write("problem,method,resolution,particles,steps,wall_s,error,threads\n")
        for method, n, parts, steps, wall, err in rows:
            f.write(f'{name},"{method}",{n},{parts},{steps},{wall:.3f},{err:.4e},{p["threads"]}\n')
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    orders = {}
    for method in p["methods"]:
        r = [x for x in rows if x[0] == method]
        res = [x[2] ** (1.0 / p["dim"]) for x in r]  # particles per dimension
        orders[method] = -fit(res, [x[5] for x in r])
        ax.loglog([x[4] for x in r], [x[5] for x in r], "o-",
                  label=f"ksph {method} (order {orders[method]:.2f})")
    if name == "swift_sod":
        for label, pts in SWIFT_SOD.items():
            ax.loglog([a for a, _ in pts], [b for _, b in pts], "s--", label=label + ", 900-7200 particles")
    ax.set_xlabel(f"wall seconds of the step loop ({p['threads']} thread{'s' if p['threads'] > 1 else ''})")
    ax.set_ylabel(p["label"])
    ax.set_title(f"{name}: error against run time")
    ax.grid(True, which="both", alpha=0.3)
    # below the axes: inside, it hid the largest rungs
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14))
    fig.savefig(os.path.join(OUT, f"accuracy_{name}.png"), dpi=110, bbox_inches="tight")
    plt.close(fig)
    return orders


def read(name):
    import csv
    with open(os.path.join(OUT, f"accuracy_{name}.csv")) as f:
        return [(r["method"], int(r["resolution"]), int(r["particles"]), int(r["steps"]), float(r["wall_s"]),
                 float(r["error"])) for r in csv.DictReader(f)]


def main():
    os.makedirs(OUT, exist_ok=True)
    if REPLOT:
        for name, p in PROBLEMS.items():
            if (not ONLY or name in ONLY) and os.path.exists(os.path.join(OUT, f"accuracy_{name}.csv")):
                write(name, p, read(name))
        return
    with tempfile.TemporaryDirectory() as tmp:
        for name, p in PROBLEMS.items():
            if ONLY and name not in ONLY:
                continue
            orders = write(name, p, ladder(name, p, tmp))
            print(f"{name}: fitted orders against resolution: " +
                  ", ".join(f"{m} {o:.2f}" for m, o in orders.items()), flush=True)


if __name__ == "__main__":
    main()
