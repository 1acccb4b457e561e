#!/usr/bin/env python3
"""Individual time steps against global steps: a pass/fail table.

    verify_time_steps.py KSPH INPUTS_DIR [--quick] [--csv FILE] [CASE...]

Each problem runs twice at equal resolution, once with every particle on the
global step (physics.time_steps = "global") and once on its own power-of-two
step with the wake-up limiter ("individual"); the verification norm of the
individual run must lie within 5 % of the global run's, and energy within the
bound the global run meets. The limiter case runs a strong blast into cold gas
without the limiter, where particles ahead of the shock sleep through it, and
requires that run to fail the same checks the limited run passes. --quick is the
CI subset (label "fast"); the full table is the "verify" label.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "perf"))
import verify_stiff as vs  # noqa: E402  (Run, the soundness checks)

QUICK = vs.QUICK
CASES = []


def case(f):
    CASES.append((f.__name__, f))
    return f


def pair(tmp, name, scene, sets):
    g = vs.Run(tmp, name + "_global", scene, [*sets, "physics.time_steps=global"])
    i = vs.Run(tmp, name + "_individual", scene, [*sets, "physics.time_steps=individual"])
    return g, i


def within(bad, what, eg, ei, tol=0.05):
    if not abs(ei - eg) <= tol * abs(eg):
        bad.append(f"{what} {ei:.4g} not within {tol:.0%} of global {eg:.4g}")


def speedup(g, i):
    """Particle updates of the global run over those of the individual run."""
    ug = g.summary.get("time_steps", {}).get("particle_updates", float("nan"))
    ui = i.summary.get("time_steps", {}).get("particle_updates", float("nan"))
    return ug / ui if ui else float("nan")


def compare(tmp, name, scene, sets, key, energy_bound, label):
    g, i = pair(tmp, name, scene, sets)
    bad = g.soundness(energy_bound) + i.soundness(energy_bound)
    eg, ei = g.errors.get(key, float("nan")), i.errors.get(key, float("nan"))
    within(bad, key, eg, ei)
    return (not bad, f"{label}: {key} global {eg:.4g}, individual {ei:.4g} ({(ei - eg) / eg:+.1%}); "
            f"dE {g.drift:.1e} / {i.drift:.1e}; {speedup(g, i):.2f}x fewer updates",
            f"within 5 %, dE <= {energy_bound:.1e}", "; ".join(bad))


@case
def sod_1d(tmp):
    # energy: global 3.1e-6, individual 1.1e-4 (a pair's two halves are kicked at
    # different times, so individual steps conserve energy only to the step error)
    return compare(tmp, "sod", "sod_1d.toml", ["time.snapshots=1"], "L1_rho", 3e-4, "Sod 1D")


@case
def sedov_3d(tmp):
    n = 24 if QUICK else 48
    return compare(tmp, "sedov", "sedov_blast_3d.toml", [f"initial.n={n}", "time.snapshots=5"],
                   "L1_rho_binned", 1.5e-3, f"Sedov 3D {n}^3")


@case
def noh_3d(tmp):
    # at inflow Mach ~1e6 (P = 1e-12, the stiff suite's cold Noh); energy: global
    # 6.7e-5, individual 1.6e-4 at 16^3 (the stiff suite holds global to 1e-4)
    n = 16 if QUICK else 24
    return compare(tmp, "noh", "noh_3d.toml", [f"initial.n={n}", "initial.P=1e-12", "time.snapshots=2"],
                   "L1_rho", 3e-4, f"cold Noh 3D {n}^3")


@case
def noh_2d(tmp):
    n = 32 if QUICK else 64
    return compare(tmp, "noh2d", "noh_2d.toml", [f"initial.n={n}", "time.snapshots=2"], "L1_rho", 3e-4,
                   f"Noh 2D {n}^2")


@case
def gresho_2d(tmp):
    n = 32 if QUICK else 64
    return compare(tmp, "gresho", "gresho_vortex_2d.toml", [f"initial.n={n}", "time.snapshots=1"], "L1_vphi",
                   1e-4, f"Gresho {n}^2")


@case
def kelvin_helmholtz_2d(tmp):
    import kh_growth
    n = 64 if QUICK else 128
    # The mode's amplitude at the end of its linear growth (t = 1). Later, in the
    # roll-up, M(1.5) at 64^2 moves with the step itself: the global run gives
    # 0.0314 at CFL 0.3, 0.0325 at 0.25, 0.0342 at 0.2 (individual: 0.0294), so
    # 5 % there would test the step sequence, not the scheme; it is reported.
    t = 1.0 if QUICK else 1.5
    g, i = pair(tmp, "kh", "kelvin_helmholtz_2d.toml", [f"initial.n={n}"])
    bad = g.soundness(1e-4) + i.soundness(1e-4)
    mg, mi = dict(kh_growth.growth(g.out)), dict(kh_growth.growth(i.out))
    within(bad, f"M({t})", mg.get(t, float("nan")), mi.get(t, float("nan")))
    return (not bad, f"KH {n}^2: M(1.0) global {mg.get(1.0, 0):.4f}, individual {mi.get(1.0, 0):.4f}; "
            f"M(1.5) {mg.get(1.5, 0):.4f}, {mi.get(1.5, 0):.4f}; {speedup(g, i):.2f}x fewer updates",
            f"M({t}) within 5 %", "; ".join(bad))


@case
def limiter_needed(tmp):
    # A blast of E = 1 into gas at P = 1e-5: ahead of the shock the steps are
    # ~1000x the hot centre's. Without the limiter the cold particles sleep
    # through the shock: the shock lags and energy is lost. With it the shock
    # stands where global steps put it (the estimator's own resolution error,
    # a few % at 24^3, is the global run's too).
    n = 24 if QUICK else 32
    sets = [f"initial.n={n}", "time.snapshots=1"]
    ref = vs.Run(tmp, "limiter_global", "sedov_blast_3d.toml", [*sets, "physics.time_steps=global"])
    on = vs.Run(tmp, "limiter_on", "sedov_blast_3d.toml", [*sets, "physics.time_steps=individual"])
    off = vs.Run(tmp, "limiter_off", "sedov_blast_3d.toml",
                 [*sets, "physics.time_steps=individual", "physics.time_step_limiter=false"])

    def radius_error(r):
        return abs(r.errors.get("shock_radius", float("nan")) / ref.errors.get("shock_radius", float("nan")) - 1)

    bad = on.soundness(1.5e-3)
    if not radius_error(on) <= 0.01:
        bad.append(f"with the limiter the shock radius is off the global run's by {radius_error(on):.1%} (> 1 %)")
    off_fails = not off.soundness(1.5e-3) == [] or not radius_error(off) <= 0.05
    if not off_fails:
        bad.append("without the limiter the run passes too: the test cannot tell")
    return (not bad, f"{n}^3: with limiter dE {on.drift:.1e}, R off {radius_error(on):.1%}; "
            f"without dE {off.drift:.1e}, R off {radius_error(off):.1%} (R against the global run's "
            f"{ref.errors.get('shock_radius', float('nan')):.4f}, exact {ref.errors.get('shock_radius_exact', 0):.4f})",
            "with: dE <= 1.5e-3, R within 1 % of global steps'; without: fails either", "; ".join(bad))


def main():
    return vs.run_table([(n, f) for n, f in CASES if not vs.ONLY or n in vs.ONLY])


if __name__ == "__main__":
    sys.exit(main())
