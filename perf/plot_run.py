#!/usr/bin/python3
"""Turns a ksph run folder into PNGs (in RUN_DIR/plots/):
  profiles.png     1D: rho, v, P, u against x, with the exact solution if the run has one
  density_map.png  2D: the particles coloured by density (first and last snapshot)
  radial.png       2D/3D blasts and implosions: density against radius
  diagnostics.png  energies, momentum and h range over time

    /usr/bin/python3 perf/plot_run.py RUN_DIR [SNAPSHOT]
"""
import csv
import glob
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with h5py.File(path, "r") as f:
        h = f["Header"].attrs
        p = f["PartType0"]
        d = {k: p[k][:] for k in ["Coordinates", "Velocities", "Density", "Pressure", "InternalEnergy",
                                  "SmoothingLength", "Masses"]}
        d["time"] = float(h["Time"][0])
        d["dim"] = int(h["Dimension"][0])
        d["lo"] = np.array(h["BoxLowerCorner"])
        d["box"] = np.array(h["BoxSize"])
        d["name"] = h["SceneName"].decode() if isinstance(h["SceneName"], bytes) else str(h["SceneName"])
        scene = h["Scene"].decode() if isinstance(h["Scene"], bytes) else str(h["Scene"])
        d["kind"] = next((l.split("=")[1].strip().strip('"') for l in scene.splitlines()
                          if l.strip().startswith("kind")), "")
    return d


def profiles(run, d, out):
    x = d["Coordinates"][:, 0]
    fields = [("Density", "rho"), ("Velocities", "v"), ("Pressure", "P"), ("InternalEnergy", "u")]
    exact = None
    ex_path = os.path.join(run, "exact_profile.csv")
    if os.path.exists(ex_path):
        exact = np.genfromtxt(ex_path, delimiter=",", names=True)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, (key, label) in zip(axes.flat, fields):
        y = d[key][:, 0] if key == "Velocities" else d[key]
        ax.plot(x, y, ".", ms=2.5, color="tab:blue", label="ksph")
        if exact is not None and label in ("rho", "v", "P"):
            ax.plot(exact["x"], exact[label], "-", lw=1, color="k", label="exact")
        if exact is not None and label == "u":
            ax.plot(exact["x"], exact["P"] / ((GAMMA - 1) * exact["rho"]), "-", lw=1, color="k", label="exact")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0, 0].legend()
    for ax in axes[1]:
        ax.set_xlabel("x")
    fig.suptitle(f"{d['name']}  t = {d['time']:.4g}  ({len(x)} particles)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def density_map(first, last, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    vmin = min(first["Density"].min(), last["Density"].min())
    vmax = max(first["Density"].max(), last["Density"].max())
    for ax, d in zip(axes, (first, last)):
        c = d["Coordinates"]
        s = max(0.5, 4e4 / len(c))
        sc = ax.scatter(c[:, 0], c[:, 1], c=d["Density"], s=s, cmap="viridis", vmin=vmin, vmax=vmax,
                        edgecolors="none")
        ax.set_aspect("equal")
        ax.set_xlim(d["lo"][0], d["lo"][0] + d["box"][0])
        ax.set_ylim(d["lo"][1], d["lo"][1] + d["box"][1])
        ax.set_title(f"t = {d['time']:.4g}")
    fig.colorbar(sc, ax=axes, label="density", shrink=0.85)
    fig.suptitle(last["name"])
    fig.savefig(out, dpi=120)
    plt.close(fig)


def radial(d, out):
    centre = np.zeros(3)
    r = np.linalg.norm(d["Coordinates"] - centre, axis=1)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(r, d["Density"], ".", ms=2)
    ax.set_xlabel("r")
    ax.set_ylabel("density")
    ax.set_title(f"{d['name']}  t = {d['time']:.4g}")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def diagnostics(run, out):
    path = os.path.join(run, "diagnostics.csv")
    if not os.path.exists(path):
        return
    rows = list(csv.DictReader(open(path)))
    if len(rows) < 2:
        return
    col = lambda k: np.array([float(r[k]) for r in rows])  # noqa: E731
    t = col("time")
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for k in ("kinetic", "thermal", "total"):
        axes[0].plot(t, col(k), label=k)
    axes[0].set_title("energy")
    axes[0].legend()
    e0 = col("total")[0]
    axes[1].plot(t, (col("total") - e0) / abs(e0) if e0 else col("total"), label="energy drift")
    for k in ("momentum_x", "momentum_y", "momentum_z"):
        axes[1].plot(t, col(k) - col(k)[0], label=k + " drift")
    axes[1].set_title("conservation")
    axes[1].legend(fontsize=8)
    axes[2].plot(t, col("h_min"), label="h min")
    axes[2].plot(t, col("h_max"), label="h max")
    axes[2].set_yscale("log")
    axes[2].set_title("smoothing length")
    axes[2].legend()
    for ax in axes:
        ax.set_xlabel("t")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


GAMMA = 5.0 / 3.0


def main():
    global GAMMA
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    run = sys.argv[1]
    snaps = sorted(glob.glob(os.path.join(run, "snapshot_*.h5")))
    if not snaps:
        sys.exit(f"plot_run: no snapshot_*.h5 in {run}")
    last = load(sys.argv[2] if len(sys.argv) > 2 else snaps[-1])
    first = load(snaps[0])
    with np.errstate(divide="ignore", invalid="ignore"):
        g = last["Pressure"] / (last["Density"] * last["InternalEnergy"]) + 1
    GAMMA = float(np.nanmedian(g)) if np.isfinite(np.nanmedian(g)) else GAMMA
    out = os.path.join(run, "plots")
    os.makedirs(out, exist_ok=True)
    made = []
    if last["dim"] == 1:
        profiles(run, last, os.path.join(out, "profiles.png"))
        made.append("profiles.png")
    if last["dim"] == 2:
        density_map(first, last, os.path.join(out, "density_map.png"))
        made.append("density_map.png")
    if last["kind"] in ("sedov_blast", "noh"):
        radial(last, os.path.join(out, "radial.png"))
        made.append("radial.png")
    if last["dim"] == 3 and last["kind"] == "shock_tube":
        profiles(run, last, os.path.join(out, "profiles.png"))
        made.append("profiles.png")
    diagnostics(run, os.path.join(out, "diagnostics.png"))
    made.append("diagnostics.png")
    print(f"plot_run: wrote {', '.join(made)} in {out}")


if __name__ == "__main__":
    main()
