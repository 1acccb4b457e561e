#!/usr/bin/env python3
"""How far a blast on individual time steps scales over MPI ranks: the uniform
box model of perf/scaling_model.py, substep by substep, on the work and the
halo a real snapshot's time bins give.

    bash perf/run_scaling_steps.sh          # the runs it is checked against, then this
    /usr/bin/python3 perf/scaling_model_steps.py RUN_1x1 RUN_2x1 [--latency S --bandwidth B/s --png F]

RUN_1x1: a one-rank, one-thread run folder of the blast (its snapshots and
summary.json); RUN_2x1: the same scene on two ranks, one thread each.

The blast, from the one-rank snapshots: each time bin's number density as a
function of the distance to the blast's centre, measured in radial shells and
integrated over the domain cells of R ranks (ksph's grid: 2^b cells per axis,
>= 64 per rank). Particles scaled to the N asked for keep those profiles.

A block of 2^k_max substeps (k_max, the deepest bin): bin b is due every
2^(k_max - b) substeps, the limiter wakes `woken` more (the measured fraction,
spread evenly). The cut: the Morton curve at equal work, the work of a
particle 0.09 + 2^(b - k_max) updates per substep (src/parallel/work_model.hpp).
Per substep and rank r:

    t_r = a N_r + b A_r + g G_r + pack B_r                   compute, packing
          + X n_r latency + B_r / bandwidth                   point-to-point
          + C log2(R) latency + 2 cells 8 / bandwidth         collectives, the region's allreduce

N_r owned, A_r active (due and woken), G_r ghosts (the other ranks'
particles within the halo width W of r's domain cells that hold an active
particle: ksph's active region), B_r the bytes they bring (records and
refreshes), n_r the ranks they come from. b is fitted: the one-rank run's
wall time over its updates and 0.09 x its substeps x N (a = 0.09 b, the
cut's own rule). A ghost costs a, and on a substep with at least half the
particles due (the force pass then runs the half shell over every particle)
also its share of that pass at the due fraction. X = 5 exchanges and C = 6
collectives per substep. A substep takes the slowest rank's t_r (every phase
ends in an exchange). Each receiving domain cell has its own width W_c, the
largest support in or reaching into it + a typical one (parallel/ghost_sync.hpp,
since 2026-12-23); the last column gives the one run-wide width ksph used
before (the largest support anywhere + a typical one).

The check: the two-rank run's wall time and bytes against the
model's for the same run.
"""
import argparse
import glob
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scaling_model import (axis_parts, dilate, domain_bits, morton_owners, save_efficiency_figure,  # noqa: E402
                           within_halo)

WORK_SHARE = 0.09  # src/parallel/work_model.hpp: kSubstepShare


def load_snapshot(path):
    import h5py
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        x = g["Coordinates"][:]
        b = g["TimeBin"][:].astype(int)
        h = g["SmoothingLength"][:]
        dt = g["TimeStep"][:]
        L = float(np.atleast_1d(f["Header"].attrs["BoxSize"])[0])
        t = float(f["Header"].attrs["Time"])
    return dict(x=x, bin=b, h=h, dt=dt, L=L, t=t)


class Blast:
    """One snapshot's time bins as radial number-density profiles."""

    def __init__(self, snap, shells=256):
        x, L = snap["x"], snap["L"]
        spacing = L / len(x) ** (1.0 / 3.0)
        self.lo = x.min(axis=0) - 0.5 * spacing  # a lattice's first plane sits half a spacing in
        self.L = L
        self.centre = self.lo + 0.5 * L
        r = np.linalg.norm(x - self.centre, axis=1)
        self.edges = np.linspace(0.0, 0.5 * math.sqrt(3.0) * L * 1.0001, shells + 1)
        self.kmax = int(snap["bin"].max())
        # each shell's volume inside the box (points on a regular grid)
        m = 128
        g = (np.arange(m) + 0.5) / m * L
        gx, gy, gz = np.meshgrid(g, g, g, indexing="ij")
        rr = np.sqrt((gx - 0.5 * L) ** 2 + (gy - 0.5 * L) ** 2 + (gz - 0.5 * L) ** 2).ravel()
        vol = np.histogram(rr, self.edges)[0] * (L / m) ** 3
        self.density = np.zeros((self.kmax + 1, shells))  # particles per unit volume, per bin
        for k in range(self.kmax + 1):
            counts = np.histogram(r[snap["bin"] == k], self.edges)[0]
            self.density[k] = np.where(vol > 0, counts / np.maximum(vol, 1e-300), 0.0)
        self.n = len(x)
        # the largest support per shell (for halo widths per domain cell), empty shells from inside
        smax = np.zeros(shells)
        np.maximum.at(smax, np.clip(np.searchsorted(self.edges, r) - 1, 0, shells - 1), 2.0 * snap["h"])
        filled = np.nonzero(smax > 0)[0]  # an empty shell takes its nearest filled one's
        nearest = filled[np.clip(np.searchsorted(filled, np.arange(shells)), 0, len(filled) - 1)]
        self.smax = np.where(smax > 0, smax, smax[nearest])
        self.median_support = 2.0 * float(np.median(snap["h"]))
        # the halo width (parallel/ghost_sync.hpp): the largest support + one cell of the
        # neighbour grid (about a typical support)
        self.width = 2.0 * float(snap["h"].max()) + 2.0 * float(np.median(snap["h"]))

    def sample_shells(self, n):
        """the shell of each sample point, [z, y, x] over n^3 cells, and the points per cell and axis"""
        s = max(1, 128 // n)
        u = (np.arange(n * s) + 0.5) / (n * s) * self.L - 0.5 * self.L
        gz, gy, gx = np.meshgrid(u, u, u, indexing="ij")
        rr = np.sqrt(gx ** 2 + gy ** 2 + gz ** 2)
        return np.clip(np.searchsorted(self.edges, rr) - 1, 0, len(self.edges) - 2), s

    def widths(self, bits, N):
        """A halo width per domain cell, W_c (box units): the largest support among the
        particles in c or reaching into c, + one neighbour-grid cell (a typical support),
        for N particles (supports shrink as N^(-1/3))."""
        n = 1 << bits
        shell, s = self.sample_shells(n)
        scale = (self.n / N) ** (1.0 / 3.0)
        S = self.smax[shell].reshape(n, s, n, s, n, s).max(axis=(1, 3, 5)) * scale
        W = S.copy()
        cw = self.L / n
        for level in np.unique(np.round(S / cw, 1)):  # cells whose support reaches m cells out
            m = int(math.ceil(level))
            if m == 0:
                continue
            mask = S >= level * cw - 1e-12
            for axis in range(3):
                mask = dilate(mask, axis, -m, m)
            W = np.where(mask, np.maximum(W, level * cw), W)
        return W + self.median_support * scale

    def cells(self, bits, N):
        """counts[bin, z, y, x] on (2^bits)^3 domain cells for N particles in all."""
        n = 1 << bits
        shell, s = self.sample_shells(n)
        scale = N / self.n
        cell_volume = (self.L / n) ** 3
        out = np.empty((self.kmax + 1, n, n, n))
        for k in range(self.kmax + 1):
            d = self.density[k][shell].reshape(n, s, n, s, n, s).mean(axis=(1, 3, 5))
            out[k] = d * cell_volume * scale
        return out


def block_cost(blast, N, R, b_update, force_share, woken, args, per_cell=True):
    """Seconds per block on one rank and on R (and the slowest rank's compute,
    owned and ghosts), for N particles."""
    bits = domain_bits(R)
    counts = blast.cells(bits, N)
    kmax = blast.kmax
    per_substep = np.array([WORK_SHARE + 2.0 ** (k - kmax) for k in range(kmax + 1)])
    weights = np.tensordot(per_substep, counts, axes=1)
    own = morton_owners(bits, R, weights)
    total = counts.sum(axis=0)
    owned = np.bincount(own.ravel(), weights=total.ravel(), minlength=R)
    n = 1 << bits
    if per_cell:  # each receiving cell's own width, in a few classes
        Wc = blast.widths(bits, N)
        levels = np.unique(np.ceil(Wc / Wc.max() * 8) / 8 * Wc.max())
        classes = [(Wc <= lv) & (Wc > prev) for prev, lv in zip(np.r_[0.0, levels[:-1]], levels)]
        parts_of = [axis_parts(lv / blast.L * n) for lv in levels]
    else:
        W = blast.width * (blast.n / N) ** (1.0 / 3.0)  # supports shrink as N^(-1/3)
        classes, parts_of = [np.ones((n, n, n), bool)], [axis_parts(W / blast.L * n)]
    sub_a = WORK_SHARE * b_update
    t1 = t_r = compute_only = balance = 0.0
    ghost_bytes = updates = 0.0
    log2R = math.log2(R) if R > 1 else 0.0
    for j in range(kmax + 1):  # substeps whose shallowest due bin is j: 1 of them for j = 0, else 2^(j-1)
        mult = 1 if j == 0 else 2 ** (j - 1)
        active = counts[j:].sum(axis=0) * (1.0 + woken)
        act_r = np.bincount(own.ravel(), weights=active.ravel(), minlength=R)
        work = sub_a * owned + b_update * act_r
        t1 += mult * (sub_a * N + b_update * active.sum())
        updates += mult * active.sum()
        if R == 1:
            t_r += mult * work[0]
            compute_only += mult * work[0]
            balance += mult * work[0]
            continue
        # a ghost costs its part of the drift and the cell list, and when the force
        # pass runs the half shell over every particle (at least half of them due)
        # its share of the pairs, as an owned particle at the due fraction does
        frac = active.sum() / N
        ghost_cost = sub_a + (b_update * force_share * frac if frac >= 0.5 else 0.0)
        # ghosts of the ranks that work most at this substep (the slowest one's cost)
        hot = np.argsort(work)[::-1][: args.sample]
        region = active > 1e-9
        step = 0.0
        for r in hot:
            mine = (own == r) & region
            g = 0.0
            nb = 0
            if mine.any():
                cov = np.zeros(mine.shape)
                for cls, parts in zip(classes, parts_of):
                    if (mine & cls).any():
                        cov = np.maximum(cov, within_halo(mine & cls, parts))
                cov[own == r] = 0.0  # r's own cells outside the region send nothing
                g = float((cov * total).sum())
                nb = len(np.unique(own[cov > 0]))
            B = g * args.bytes_per_ghost
            t = (work[r] + ghost_cost * g + args.pack * B + args.exchanges * nb * args.latency + B / args.bandwidth)
            if t > step:
                step, step_bytes, step_compute = t, B, work[r] + ghost_cost * g
        step += args.collectives * log2R * args.latency + 2 * n ** 3 * 8 / args.bandwidth
        t_r += mult * step
        compute_only += mult * step_compute
        balance += mult * work.max()
        ghost_bytes += mult * step_bytes
    return dict(t1=t1, tR=t_r, compute=compute_only, balance=balance, substeps=2 ** kmax, updates=updates,
                bytes=ghost_bytes)


def run_folder(path):
    s = json.load(open(os.path.join(path, "summary.json")))
    snaps = sorted(glob.glob(os.path.join(path, "snapshot_*.h5")))
    return s, snaps


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("one_rank", help="run folder: the blast on 1 rank, 1 thread")
    p.add_argument("two_ranks", nargs="?", help="run folder: the same on 2 ranks, 1 thread each")
    p.add_argument("--latency", type=float, default=2e-6)
    p.add_argument("--bandwidth", type=float, default=10e9)
    p.add_argument("--pack", type=float, default=1.05e-9, help="s per byte (perf/scaling_model.py's fit)")
    p.add_argument("--bytes-per-ghost", type=float, default=12 * 8 + 6 * 8,
                   help="record (ghost_record_fields: 12 values in 3D) + the density refresh")
    p.add_argument("--exchanges", type=int, default=5, help="point-to-point exchanges per substep")
    p.add_argument("--collectives", type=int, default=6, help="collectives per substep")
    p.add_argument("--sample", type=int, default=4, help="ranks whose ghosts are counted per substep")
    p.add_argument("--png")
    a = p.parse_args()
    s1, snaps = run_folder(a.one_rank)
    ts = s1["time_steps"]
    woken = ts["woken_updates"] / max(1, ts["particle_updates"] - ts["woken_updates"])
    blasts = [Blast(load_snapshot(f)) for f in snaps[1:]]  # the first is t = 0: one bin
    N1 = s1["particles"]
    # b: the one-rank wall time over what the model counts (substeps x N x 0.09 + updates)
    wall1 = s1["wall_seconds"] - s1["phases"]["output_seconds"]
    b_update = wall1 / (ts["particle_updates"] + WORK_SHARE * N1 * s1["steps"])
    force_share = s1["phases"]["force_seconds"] / wall1
    print(f"one rank: {N1} particles, {s1['steps']} substeps, {ts['particle_updates']} updates "
          f"(woken {woken:.2f} per due) in {wall1:.2f} s: b = {b_update:.3g} s per update, a = 0.09 b, "
          f"the force pass {force_share:.2f} of it")

    def over_run(N, R, per_cell=True):
        """block_cost's sums over the run: each snapshot's blocks stand for the
        interval before it."""
        costs = [block_cost(bl, N, R, b_update, force_share, woken, a, per_cell) for bl in blasts]
        return {key: blocks * sum(c[key] for c in costs) for key in costs[0]}

    blocks = ts["blocks"] / len(blasts)  # the run's blocks, spread evenly over the intervals
    one = over_run(N1, 1)
    print(f"model on one rank: {one['substeps']:.0f} substeps, {one['updates']:.0f} updates, {one['t1']:.2f} s "
          f"(the snapshots' bins stand for their intervals; the predictions below are ratios to it)")
    if a.two_ranks:
        s2, _ = run_folder(a.two_ranks)
        two = over_run(N1, 2)
        T1m, T2m, C2m = two["t1"], two["tR"], two["compute"]
        pr = s2["per_rank"]
        wall2 = s2["wall_seconds"] - s2["phases"]["output_seconds"]
        print(f"two ranks: measured {wall2:.2f} s (compute {max(pr['step_seconds_outside_exchange']):.2f}, "
              f"exchange {max(pr['exchange_seconds']):.2f}; 2 ranks / 1 rank {wall2 / wall1:.2f}); "
              f"modelled {T2m / T1m * wall1:.2f} s (compute {C2m / T1m * wall1:.2f}; {T2m / T1m:.2f}); "
              f"measured / modelled {wall2 / (T2m / T1m * wall1):.2f}")
        print(f"  per substep: modelled bytes {two['bytes'] / two['substeps']:.0f}; measured bytes sent "
              f"{np.mean(pr['bytes_sent']) / s2['steps']:.0f}, "
              f"messages {np.mean(pr['messages_sent']) / s2['steps']:.1f}, ghosts per owned "
              f"{np.mean(pr['ghosts_per_owned']):.2f}")
    print(f"\n## Predictions (latency {a.latency:.1e} s, bandwidth {a.bandwidth:.1e} B/s)\n")
    print("| N | ranks | particles per rank | efficiency | compute only | owned work only (the cut's balance) | "
          "efficiency, one run-wide halo width (before) |\n|---|---|---|---|---|---|---|")
    curves = {}
    for N in (100 ** 3, 256 ** 3):
        for R in (2, 8, 64, 512, 4096):
            if N / R < 2000:
                continue
            o, c = over_run(N, R), over_run(N, R, per_cell=False)
            eff, comp, bal = (o["t1"] / (R * o[key]) for key in ("tR", "compute", "balance"))
            cell = c["t1"] / (R * c["tR"])
            curves.setdefault(N, []).append((R, eff, comp, bal, cell))
            print(f"| {round(N ** (1 / 3))}^3 | {R} | {N / R:.3g} | {eff:.2f} | {comp:.2f} | {bal:.2f} | {cell:.2f} |",
                  flush=True)
    if a.png:
        def draw(ax):
            for (N, pts), colour in zip(curves.items(), ("C0", "C1")):
                R, eff, comp, bal, cell = zip(*pts)
                side = round(N ** (1 / 3))
                ax.semilogx(R, eff, "o-", color=colour, label=f"Sedov {side}^3, individual steps")
                ax.semilogx(R, bal, "s:", color=colour, label=f"Sedov {side}^3, owned work only (the cut's balance)")
                ax.semilogx(R, cell, "^--", color=colour, label=f"Sedov {side}^3, one run-wide halo width (before)")

        save_efficiency_figure(a.png, f"ksph individual steps on a blast: latency {a.latency:.0e} s, "
                               f"{a.bandwidth:.0e} B/s", "strong-scaling efficiency (model)", draw)
    return 0


if __name__ == "__main__":
    sys.exit(main())
