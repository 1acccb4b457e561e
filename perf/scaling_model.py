#!/usr/bin/env python3
"""How far a ksph run scales over MPI ranks: the halo it sends and the step time it
predicts, for a uniform periodic 3D box, from the code's own domain rules.

    /usr/bin/python3 perf/scaling_model.py              # the check, then the predictions
    /usr/bin/python3 perf/scaling_model.py --latency 1.5e-6 --bandwidth 12e9 --png out.png

Halo (ksph's rules, src/parallel/domain_map.hpp, for a uniform density): 2^b
domain cells per axis (the smallest b with >= 64 cells per rank), in Morton
order, cut at equal counts; a particle goes as a ghost to every other rank
with a domain cell within W of it along every axis, W the halo width.
W = w * (mean spacing), w measured by the pair census (5.186 spacings for the
blast's cubic spline at 48 neighbours: 0.3241, 0.2161, 0.1621 at 16^3, 24^3,
32^3). Checked against the census's ghost counts on 2 and 3 ranks.

Step time of the slowest rank (every phase ends in a collective):
    T = t_p owned + t_g ghosts + X (neighbour ranks) latency
        + bytes_per_ghost * ghosts * (X_bytes / bandwidth + pack)
t_p: one evaluation's seconds per particle on one core; t_g: a ghost's share,
its force-pass seconds per particle on one rank (ghosts run no density pass,
and the half shell skips the windows of a ghost that hold no owned
particle); X: the messages per step (migration, ghosts, refreshes); pack:
seconds per byte to pack and unpack (fitted to the 2-rank box here, where the
transfer is shared memory). The defaults are this machine's measurements
(perf/README.md, "A scaling model"); --latency and --bandwidth describe the
cluster.
"""
import argparse
import math
import sys

import numpy as np

# measured on this machine (2026-12-17, after the kept buffers and row-wise packing): see perf/README.md
CENSUS = {(16, 2): 4096, (16, 3): 8192, (24, 2): 11520, (24, 3): 24856, (32, 2): 20480, (32, 3): 47920}
BOX32 = dict(n=32, evaluations=9, one_rank_compute=0.995, one_rank_force=0.521, two_rank_compute=(0.678, 0.678),
             two_rank_exchange=(0.0247, 0.0268))


def domain_bits(ranks, dim=3):
    bits = 1
    while 2 ** (bits * dim) < 64 * ranks and bits < 20 // dim + 1:
        bits += 1
    return bits


def morton_rank(bits):
    """k[z, y, x]: each domain cell's place on ksph's Morton curve (bit order z, y, x)."""
    n = 1 << bits
    c = np.arange(n ** 3, dtype=np.int64)
    xyz = [c % n, (c // n) % n, c // (n * n)]
    key = np.zeros_like(c)
    for b in range(bits - 1, -1, -1):
        for d in (2, 1, 0):
            key = (key << 1) | ((xyz[d] >> b) & 1)
    order = np.argsort(key, kind="stable")
    k = np.empty_like(order)
    k[order] = np.arange(len(order))
    return k.reshape(n, n, n)


def morton_owners(bits, ranks, weights=None):
    """owner[z, y, x], the Morton curve cut at equal counts, or at equal weight as
    DomainMap::cut does (a cell goes to the rank whose share holds its middle)."""
    k = morton_rank(bits)
    if weights is None:
        return ((2 * k + 1) * ranks // (2 * k.size)).astype(np.int64)
    w = weights.ravel()[np.argsort(k.ravel())]  # in curve order
    mid = np.cumsum(w) - 0.5 * w
    owner_along = np.clip((mid * ranks / w.sum()).astype(np.int64), 0, ranks - 1)
    return owner_along[k]


def axis_parts(wc):
    """The parts of a domain cell along one axis, for a halo wc cells wide:
    (length, lowest offset, highest offset) of the cells within wc of its points."""
    k = int(math.floor(wc))
    f = wc - k
    if f == 0.0:
        return [(1.0, -k, k)]
    if f <= 0.5:
        return [(f, -k - 1, k), (1.0 - 2.0 * f, -k, k), (f, -k, k + 1)]
    return [(1.0 - f, -k - 1, k), (2.0 * f - 1.0, -k - 1, k + 1), (1.0 - f, -k, k + 1)]


def dilate(a, axis, lo, hi):
    """b[c] = any a[c + o] for o in lo..hi (periodic)."""
    out = np.zeros_like(a)
    for o in range(lo, hi + 1):
        out |= np.roll(a, -o, axis=axis)
    return out


def within_halo(mine, parts):
    """The fraction of each cell [z, y, x] within the halo width of the cells in
    `mine` (0 on those cells themselves): what a rank holding them receives."""
    covered = np.zeros(mine.shape)
    for lx, x0, x1 in parts:
        ax = dilate(mine, 2, x0, x1)
        for ly, y0, y1 in parts:
            ay = dilate(ax, 1, y0, y1)
            for lz, z0, z1 in parts:
                covered += lx * ly * lz * dilate(ay, 0, z0, z1)
    covered[mine] = 0.0
    return covered


def halo(N, ranks, w, sample=8):
    """Per rank (an even sample of `sample` ranks beyond that many): owned particles,
    ghosts received and the ranks they come from, for a uniform density under
    ksph's rule (a particle goes to each rank with a domain cell within W of it
    along every axis)."""
    owned = np.full(ranks, N / ranks)
    if ranks == 1:
        return owned, np.zeros(1), np.zeros(1)
    bits = domain_bits(ranks)
    n = 1 << bits
    own = morton_owners(bits, ranks)
    parts = axis_parts(w / N ** (1.0 / 3.0) * n)
    per_cell = N / n ** 3
    qs = range(ranks) if ranks <= sample else np.unique(np.linspace(0, ranks - 1, sample).astype(int))
    ghosts, neighbours = [], []
    for q in qs:
        covered = within_halo(own == q, parts)
        ghosts.append(covered.sum() * per_cell)
        neighbours.append(len(np.unique(own[covered > 0])))
    return owned[:len(ghosts)], np.array(ghosts), np.array(neighbours)


def step_time(N, ranks, a):
    """The slowest rank's compute and exchange seconds per evaluation, its ghosts per owned, its neighbours."""
    owned, ghosts, neighbours = halo(N, ranks, a.spacings)
    k = int(np.argmax(owned + ghosts))
    g = ghosts[k]
    compute = a.t_particle * owned[k] + a.t_ghost * g
    exchange = a.messages * neighbours[k] * a.latency + a.bytes_per_ghost * g * (
        a.message_bytes / a.bandwidth + a.pack)
    return compute, exchange, g / owned[k], int(neighbours[k])


def save_efficiency_figure(path, title, ylabel, draw):
    """Efficiency against ranks, as both models plot it; draw(ax) puts the curves on."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    draw(ax)
    ax.set_xlabel("MPI ranks (one core each)")
    ax.set_ylabel(ylabel)
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"\nwrote {path}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    e = BOX32["evaluations"]
    n32 = BOX32["n"] ** 3
    p.add_argument("--spacings", type=float, default=5.186, help="halo width in mean particle spacings")
    p.add_argument("--t-particle", type=float, default=BOX32["one_rank_compute"] / (e * n32),
                   help="seconds per particle per evaluation on one core")
    p.add_argument("--t-ghost", type=float, default=BOX32["one_rank_force"] / (e * n32),
                   help="seconds per ghost per evaluation: its force-pass share (no density pass)")
    p.add_argument("--bytes-per-ghost", type=float, default=184 + 9 * 8,
                   help="record (184 B: the box's fields) + refreshed values (9 doubles) per ghost")
    p.add_argument("--messages", type=int, default=5, help="exchanges per step")
    p.add_argument("--message-bytes", type=float, default=1.0,
                   help="how many times the ghost bytes cross the network per step")
    p.add_argument("--pack", type=float, default=None, help="seconds per byte to pack + unpack")
    p.add_argument("--latency", type=float, default=2e-6, help="seconds per message")
    p.add_argument("--bandwidth", type=float, default=10e9, help="bytes per second per rank")
    p.add_argument("--png", help="write the efficiency curves here")
    a = p.parse_args()
    owned, g, _ = halo(n32, 2, a.spacings)
    if a.pack is None:  # this machine: the exchange of the 2-rank box, shared memory, nearly all pack/unpack
        a.pack = np.mean(BOX32["two_rank_exchange"]) / (e * g[0] * a.bytes_per_ghost)

    print("## Check against this machine\n")
    print("| case | ghosts measured | ghosts modelled | ratio |\n|---|---|---|---|")
    worst = 0.0
    for (side, ranks), measured in sorted(CENSUS.items()):
        modelled = halo(side ** 3, ranks, a.spacings)[1].sum()
        worst = max(worst, abs(modelled / measured - 1))
        print(f"| {side}^3 on {ranks} ranks | {measured} | {modelled:.0f} | {modelled / measured:.3f} |")
    t1 = a.t_particle * e * n32
    model_compute = e * (a.t_particle * owned[0] + a.t_ghost * g[0])
    model_exchange = e * a.bytes_per_ghost * g[0] * a.pack  # pack is fitted to this run: equal by construction
    mc, mx = np.mean(BOX32["two_rank_compute"]), np.mean(BOX32["two_rank_exchange"])
    print(f"\nbox 32^3, 8 steps + the first evaluation, 1 thread per rank: 1 rank {t1:.2f} s of compute;"
          f" 2 ranks: compute modelled {model_compute:.2f} s, measured {mc:.2f} s "
          f"({model_compute / mc:.2f}x); exchange {model_exchange:.2f} s (pack fitted to it), measured {mx:.2f} s")
    if worst > 0.2:
        print(f"the halo model is off by {worst:.0%} (> 20 %)", file=sys.stderr)
        return 1

    print(f"\n## Predictions (latency {a.latency:.1e} s, bandwidth {a.bandwidth:.1e} B/s, "
          f"t_p {a.t_particle:.2e} s, t_g {a.t_ghost:.2e} s, {a.bytes_per_ghost:.0f} B per ghost)\n")
    ranks_list = [1, 2, 8, 64, 512, 4096]
    curves = {}
    print("| run | ranks | particles per rank | ghosts per owned | neighbour ranks | efficiency | "
          "efficiency, exchange hidden |\n|---|---|---|---|---|---|---|")
    for label, kind, size in (("strong 256^3", "strong", 256 ** 3), ("strong 1024^3", "strong", 1024 ** 3),
                              ("weak 1e6 per rank", "weak", 1e6)):
        base = sum(step_time(size, 1, a)[:2])
        for R in ranks_list:
            N = size if kind == "strong" else size * R
            if N / R < 2000:
                continue
            compute, exchange, gpo, nb = step_time(N, R, a)
            scale = R if kind == "strong" else 1
            eff, hidden = base / (scale * (compute + exchange)), base / (scale * compute)
            curves.setdefault(label, []).append((R, eff, hidden))
            print(f"| {label} | {R} | {N / R:.3g} | {gpo:.2f} | {nb} | {eff:.2f} | {hidden:.2f} |")
    if a.png:
        def draw(ax):
            for (label, pts), colour in zip(curves.items(), ("C0", "C1", "C2")):
                R, eff, teff = zip(*pts)
                ax.semilogx(R, eff, "o-", color=colour, label=label)
                ax.semilogx(R, teff, "s--", color=colour, label=f"{label}, exchange hidden")
            ax.axhline(0.6, color="grey", lw=0.8, ls=":")
            ax.text(1.2, 0.62, "SWIFT: > 60 % strong, 512-fold cores (Schaller+ 2016)", fontsize=7, color="grey")

        save_efficiency_figure(a.png, "ksph scaling model: uniform 3D box", "parallel efficiency (model)", draw)
    return 0


if __name__ == "__main__":
    sys.exit(main())
