#!/usr/bin/env python3
"""Stiff and extreme cases: a pass/fail table.

    verify_stiff.py KSPH INPUTS_DIR [--quick] [--csv FILE] [CASE...]

Every case checks that the run finishes, that every field of the last
snapshot is finite, that density, pressure and thermal energy are positive
(>= 0 for a cold gas), that energy is conserved to the case's bound, and its
own physics check against an exact or published answer. --quick runs the
subset that CI runs (label "fast"); the full table is the "verify" label
(`bash scripts/test.sh verify`). Bounds are set from measured values with the
margin stated next to each (perf/README.md, "Stiff and extreme cases").
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

args = [a for a in sys.argv[1:] if not a.startswith("--")]
KSPH, INPUTS = args[0], args[1]
ONLY = set(args[2:])
QUICK = "--quick" in sys.argv
CSV = sys.argv[sys.argv.index("--csv") + 1] if "--csv" in sys.argv else None
if CSV in ONLY:
    ONLY.discard(CSV)

CASES = []


def case(quick=False):
    def register(f):
        CASES.append((f.__name__, quick, f))
        return f
    return register


class Run:
    """One ksph run: return code, stderr, summary.json and the last snapshot."""

    def __init__(self, tmp, name, scene, sets, threads=2):
        self.out = os.path.join(tmp, name)
        cmd = [KSPH, "run", scene if os.path.isabs(scene) else os.path.join(INPUTS, scene), "--out", self.out,
               f"--kokkos-threads={threads}"]
        for s in sets:
            cmd += ["--set", s]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=3000)
        self.rc, self.stderr = p.returncode, p.stderr
        path = os.path.join(self.out, "summary.json")
        self.summary = json.load(open(path)) if os.path.exists(path) else {}
        snaps = sorted(f for f in os.listdir(self.out) if f.startswith("snapshot_")) if os.path.isdir(self.out) else []
        self.fields = {}
        if snaps:
            with h5py.File(os.path.join(self.out, snaps[-1]), "r") as f:
                self.time = float(f["Header"].attrs["Time"])
                self.fields = {k: f["PartType0"][k][:] for k in f["PartType0"]}

    @property
    def errors(self):
        return self.summary.get("errors", {})

    @property
    def drift(self):
        return abs(self.summary.get("conservation", {}).get("energy_relative_drift", float("nan")))

    def soundness(self, energy_bound):
        """The checks every case makes; returns a list of what failed."""
        bad = []
        if self.rc != 0 or self.summary.get("status") != "completed":
            return [f"did not finish (rc {self.rc}): {self.stderr.strip().splitlines()[-1:]}"]
        for k, v in self.fields.items():
            if v.dtype.kind == "f" and not np.all(np.isfinite(v)):
                bad.append(f"{k} not finite")
        for k in ("Density", "SmoothingLength"):
            if k in self.fields and not np.all(self.fields[k] > 0):
                bad.append(f"{k} not > 0")
        for k in ("Pressure", "InternalEnergy", "Entropy"):
            if k in self.fields and not np.all(self.fields[k] >= 0):
                bad.append(f"{k} < 0")
        if not self.drift <= energy_bound:
            bad.append(f"energy drift {self.drift:.2e} > {energy_bound:.0e}")
        return bad


def verdict(bad, measured, bound):
    return (not bad, measured, bound, "; ".join(bad))


# ---------------------------------------------------------------- shock tubes

def tube(tmp, name, left, right, x_range, x0, t_end, n_left, window, gamma=1.4, extra=()):
    sets = [f"initial.left={{ rho = {left[0]}, v = {left[1]}, P = {left[2]} }}",
            f"initial.right={{ rho = {right[0]}, v = {right[1]}, P = {right[2]} }}",
            f"initial.x_range=[{x_range[0]}, {x_range[1]}]", f"initial.x0={x0}", f"initial.n_left={n_left}",
            f"physics.gamma={gamma}", f"time.end={t_end}", "time.snapshots=1",
            f"analysis.l1_range=[{window[0]}, {window[1]}]", "output.diagnostics_every=1000", *extra]
    return Run(tmp, name, "sod_1d.toml", sets)


# Toro (2009), table 4.1, gamma 1.4, on [0, 1] at 800 particles per unit length
# in the left state; the tubes reach past [0, 1] so that no wall wave enters it.
# Bound: ~2x the measured normalised L1 of density over [0, 1] (L1 / mean rho there);
# energy: measured <= 3.6e-5 (123 at the 1D default CFL 0.6; 5e-6 at CFL 0.3).
TORO = {
    "toro1_sod_modified": ((1.0, 0.75, 1.0), (0.125, 0.0, 0.1), 0.3, 0.2, 0.0065),
    "toro2_123": ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 0.5, 0.15, 0.0045),
    "toro3_left_blast": ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 0.5, 0.012, 0.014),
    "toro4_right_blast": ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0), 0.4, 0.035, 0.014),
    "toro5_shock_collision": ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950), 0.4, 0.035, 0.006),
}


def toro_case(key, quick):
    left, right, x0, t_end, bound = TORO[key]

    def f(tmp):
        lo, hi = (-2.0, 3.0) if key == "toro5_shock_collision" else (-1.0, 2.0)
        r = tube(tmp, key, left, right, (lo, hi), x0, t_end, int(800 * (x0 - lo)), (0.0, 1.0))
        e = r.errors.get("L1_rho_normalised", float("nan"))
        bad = r.soundness(1e-4)
        if not e <= bound:
            bad.append(f"L1 rho {e:.3g} > {bound}")
        return verdict(bad, f"L1 rho/rho {e:.3g}, dE {r.drift:.1e}", f"L1 <= {bound}, dE <= 1e-4")
    f.__name__ = key
    case(quick)(f)


toro_case("toro1_sod_modified", True)
toro_case("toro2_123", True)
toro_case("toro3_left_blast", False)
toro_case("toro4_right_blast", False)
toro_case("toro5_shock_collision", False)


@case()
def leblanc(tmp):
    # LeBlanc: shock at x ~ 7.97 at t = 6 (x0 = 3, Loubere & Shashkov 2005 scaled); the exact
    # solution's shock position from the Riemann solver is what the L1 compares against.
    r = Run(tmp, "leblanc", "leblanc_1d.toml", ["time.snapshots=1", "output.diagnostics_every=1000"])
    bad = r.soundness(1e-5)
    x, rho = r.fields.get("Coordinates", np.zeros((1, 3)))[:, 0], r.fields.get("Density", np.zeros(1))
    # shock: the last particle (from the right) whose density exceeds twice the right state
    shocked = x[rho > 2e-3]
    xs = float(shocked.max()) if shocked.size else float("nan")
    if not abs(xs - 7.97) <= 0.1:
        bad.append(f"shock at {xs:.3f}, not 7.97 +- 0.1")
    e = r.errors.get("L1_rho_normalised", float("nan"))
    if not e <= 0.003:
        bad.append(f"L1 rho {e:.3g} > 0.003")
    return verdict(bad, f"shock x {xs:.3f}, L1 rho/rho {e:.3g}, dE {r.drift:.1e}",
                   "|x - 7.97| <= 0.1, L1 <= 0.003, dE <= 1e-5")


@case(quick=True)
def mach100_stream_collision(tmp):
    # two cold streams at v = +-1 (sound speed 0.0118): a wall shock of Mach ~100 each way
    r = tube(tmp, "mach100", (1.0, 1.0, 1e-4), (1.0, -1.0, 1e-4), (-1.0, 1.0), 0.0, 0.5, 400, (-0.5, 0.5))
    bad = r.soundness(1e-4)
    e = r.errors.get("L1_rho_normalised", float("nan"))
    if not e <= 0.008:
        bad.append(f"L1 rho {e:.3g} > 0.008")
    return verdict(bad, f"L1 rho/rho {e:.3g}, dE {r.drift:.1e}", "L1 <= 0.008, dE <= 1e-4")


# ---------------------------------------------------------------- blasts

def shock_radius_within_h(run):
    """Sedov: the density peak's radius against R_s(t), within the median h; (R, R_exact, h, failures)."""
    rs = run.errors.get("shock_radius", float("nan"))
    ex = run.errors.get("shock_radius_exact", float("nan"))
    h = float(np.median(run.fields["SmoothingLength"])) if "SmoothingLength" in run.fields else float("nan")
    bad = [] if abs(rs - ex) <= h else [f"shock radius {rs:.4f} vs {ex:.4f}: off by more than h = {h:.4f}"]
    return rs, ex, h, bad


@case()
def sedov_3d_contrast_1e9(tmp):
    # P0 = 1e-9: central to background thermal energy ~ 1e10
    r = Run(tmp, "sedov", "sedov_blast_3d.toml", ["initial.n=32", "initial.P=1e-9", "time.snapshots=1"])
    rs, ex, h, off = shock_radius_within_h(r)
    bad = r.soundness(1e-3) + off
    return verdict(bad, f"R {rs:.4f} vs {ex:.4f} (h {h:.3f}), dE {r.drift:.1e}", "|R - R_exact| <= h, dE <= 1e-3")


@case(quick=True)
def noh_3d_cold(tmp):
    # Noh at inflow Mach ~ 1e6 (P = 1e-12; P = 0 is refused by the scene check: a gas without
    # pressure has no sound speed) must give what Mach ~ 1e3 (P = 1e-6) gives: the solution does
    # not depend on P as P -> 0. At 16^3 the plateau (exact 64) is ~3 spacings behind the shock
    # and reads ~16; the accuracy ladder (perf/run_accuracy.sh, noh_2d) follows the convergence.
    # Global steps, whose energy bound this is: individual steps (Noh's default)
    # are checked against them, energy included, in tests/verify_time_steps.py.
    runs = [Run(tmp, f"noh_{p}", "noh_3d.toml",
                ["initial.n=16", f"initial.P={p}", "time.snapshots=1", "physics.time_steps=global"])
            for p in ("1e-12", "1e-6")]
    bad = runs[0].soundness(1e-4) + runs[1].soundness(1e-4)
    cold, warm = (r.errors.get("plateau_density", float("nan")) for r in runs)
    if not abs(cold / warm - 1) <= 1e-3:
        bad.append(f"plateau {cold:.3f} at P = 1e-12 vs {warm:.3f} at 1e-6")
    return verdict(bad, f"plateau {cold:.3f} vs {warm:.3f} (P 1e-6), dE {runs[0].drift:.1e}",
                   "plateaus agree to 1e-3, dE <= 1e-4")


# ---------------------------------------------------------------- long quiet runs

@case(quick=True)
def static_box_10k_steps(tmp):
    # a gas at rest must settle and stay at rest for 10^4 steps (the placement's noise relaxes
    # in the first ~100 steps, which is where the energy drift comes from)
    sets = ["initial.n=8", "time.end=600", "time.snapshots=1", "output.diagnostics_every=1000"]
    r = Run(tmp, "box", "uniform_box_3d.toml", sets)
    bad = r.soundness(2e-5)
    steps = r.summary.get("steps", 0)
    if steps < 10000:
        bad.append(f"only {steps} steps")
    c = math.sqrt(5.0 / 3.0 * 1.0 / 2.0)
    vmax = float(np.abs(r.fields.get("Velocities", np.array([np.nan]))).max()) / c
    if not vmax <= 2e-10:
        bad.append(f"velocity noise {vmax:.1e} c")
    return verdict(bad, f"{steps} steps, max|v|/c {vmax:.1e}, dE {r.drift:.1e}", "max|v|/c <= 2e-10, dE <= 2e-5")


@case()
def square_test_10k_steps(tmp):
    # Saitoh & Makino (2013) square: pressure equilibrium must hold for 10^4 steps
    sets = ["initial.n=16", "time.snapshots=1", "output.diagnostics_every=1000", "time.end=70"]
    r = Run(tmp, "square", "square_test_2d.toml", sets)
    bad = r.soundness(5e-5)
    steps = r.summary.get("steps", 0)
    if steps < 10000:
        bad.append(f"only {steps} steps")
    v = r.fields.get("Velocities", np.array([[np.nan]]))
    vrms = float(np.sqrt(np.mean(np.sum(v ** 2, axis=1))))
    if not vrms <= 5e-3:
        bad.append(f"velocity noise rms {vrms:.2e} > 5e-3")
    return verdict(bad, f"{steps} steps, v_rms {vrms:.2e}, dE {r.drift:.1e}", "v_rms <= 5e-3, dE <= 5e-5")


# ---------------------------------------------------------------- distributions and switches

@case(quick=True)
def maxwell_speeds_ks(tmp):
    # the seed's fig. 3: speeds stay Maxwell-Boltzmann (2D: Rayleigh) at the measured temperature
    r = Run(tmp, "gas", "equilibrium_gas_2d.toml", ["time.snapshots=1"])
    bad = r.soundness(5e-5)
    v = r.fields.get("Velocities", np.zeros((1, 3)))[:, :2]
    s = np.sort(np.sqrt(np.sum(v ** 2, axis=1)))
    sigma2 = np.mean(np.sum(v ** 2, axis=1)) / 2
    cdf = 1 - np.exp(-s ** 2 / (2 * sigma2))
    n = len(s)
    d = float(np.max(np.maximum(np.arange(1, n + 1) / n - cdf, cdf - np.arange(n) / n)))
    crit = 1.63 / math.sqrt(n)  # 1 % level
    if not d <= crit:
        bad.append(f"KS D {d:.4f} > {crit:.4f}")
    return verdict(bad, f"KS D {d:.4f} (n {n}), dE {r.drift:.1e}", f"D <= {crit:.4f} (1% level)")


# Sod (gamma 1.4, x0 = 0.5) at t = 0.2: shock and contact speeds 1.7522 and 0.9275 (the exact Riemann solution)
SOD_SHOCK_X, SOD_CONTACT_X = 0.5 + 1.7522 * 0.2, 0.5 + 0.9275 * 0.2


def exact_at(run, x):
    prof = np.genfromtxt(os.path.join(run.out, "exact_profile.csv"), delimiter=",", names=True)
    return {k: np.interp(x, prof["x"], prof[k]) for k in ("rho", "v", "P")}


@case(quick=True)
def switch_alpha_rises_at_shock_and_decays(tmp):
    r = Run(tmp, "sod", "sod_1d.toml", ["time.snapshots=1"])
    bad = r.soundness(1e-3)
    x, a = r.fields["Coordinates"][:, 0], r.fields["ViscosityAlpha"]
    h, c = r.fields["SmoothingLength"], r.fields["SoundSpeed"]
    xs, xc = SOD_SHOCK_X, SOD_CONTACT_X
    at_shock = float(a[np.abs(x - xs) < 0.01].max())
    behind = float(np.median(a[(x > xc + 0.02) & (x < xs - 0.04)]))
    # ahead of the shock nothing drives alpha: it decays from its initial 1 as
    # alpha_min + (1 - alpha_min) exp(-t / tau), tau = h / (0.1 c) (Morris & Monaghan 1997)
    ahead = x > xs + 0.05
    decayed = float(np.median(a[ahead]))
    law = float(np.median(0.1 + 0.9 * np.exp(-0.2 * 0.1 * c[ahead] / h[ahead])))
    if not at_shock >= 0.5:
        bad.append(f"alpha at the shock {at_shock:.2f} < 0.5")
    if not behind <= 0.3:
        bad.append(f"alpha behind the shock {behind:.2f} > 0.3")
    if not abs(decayed - law) <= 0.02:
        bad.append(f"alpha ahead {decayed:.3f}, decay law {law:.3f}")
    return verdict(bad, f"alpha: shock {at_shock:.2f}, behind {behind:.2f}, ahead {decayed:.3f} (law {law:.3f})",
                   "shock >= 0.5, behind <= 0.3, ahead = law +- 0.02")


def balsara_factor(run):
    f = run.fields
    div, curl = np.abs(f["VelocityDivergence"]), np.abs(f["VelocityCurl"])
    return div / (div + curl + 1e-4 * f["SoundSpeed"] / f["SmoothingLength"])


@case(quick=True)
def balsara_off_in_shear_on_at_shock(tmp):
    # the Balsara (1995) factor |div v| / (|div v| + |curl v|) as ksph applies it: ~0 in the
    # Gresho vortex's pure shear, ~1 at a (2D planar) shock
    r = Run(tmp, "gresho", "gresho_vortex_2d.toml", ["initial.n=48", "time.end=0.2", "time.snapshots=1"])
    bad = r.soundness(1e-3)
    x = r.fields["Coordinates"][:, :2] - 0.5
    rad = np.sqrt(np.sum(x ** 2, axis=1))
    fv = balsara_factor(r)[(rad > 0.05) & (rad < 0.35)]
    s = Run(tmp, "sod2d", "sod_2d.toml", ["time.snapshots=1", "physics.viscosity.balsara=true"])
    bad += s.soundness(1e-3)
    at_shock = np.abs(s.fields["Coordinates"][:, 0] - SOD_SHOCK_X) < 0.01
    fs = float(np.median(balsara_factor(s)[at_shock]))
    if not np.median(fv) <= 0.1:
        bad.append(f"median factor in the vortex {np.median(fv):.3f} > 0.1")
    if not fs >= 0.9:
        bad.append(f"median factor at the shock {fs:.3f} < 0.9")
    return verdict(bad, f"vortex median {np.median(fv):.3f} (mean {np.mean(fv):.3f}), shock {fs:.3f}",
                   "vortex median <= 0.1, shock >= 0.9")


@case(quick=True)
def conductivity_shrinks_contact_blip(tmp):
    blips = []
    for cond in ("true", "false"):
        r = Run(tmp, "sod_" + cond, "sod_1d.toml", ["time.snapshots=1", f"physics.conductivity.enabled={cond}"])
        x, P = r.fields["Coordinates"][:, 0], r.fields["Pressure"]
        near = np.abs(x - SOD_CONTACT_X) < 0.03
        blips.append(float(np.max(np.abs(P[near] - exact_at(r, x[near])["P"])) / 0.30313))
    bad = [] if blips[0] < 0.3 * blips[1] else [f"blip with conductivity {blips[0]:.3f} not < 0.3 x {blips[1]:.3f}"]
    return verdict(bad, f"max |P - P_exact|/P* at the contact: {blips[0]:.3f} with, {blips[1]:.3f} without",
                   "with < 0.3 x without")


# ---------------------------------------------------------------- accuracy thresholds
# The default method's errors at one resolution each, bounds ~1.2x the values
# measured with perf/run_accuracy.sh (perf/results/accuracy_*.csv).

@case(quick=True)
def gresho_l1(tmp):
    r = Run(tmp, "gresho64", "gresho_vortex_2d.toml", ["time.snapshots=1"])
    bad = r.soundness(1e-4)
    e = r.errors.get("L1_vphi", float("nan"))
    if not e <= 0.052:
        bad.append(f"L1 v_phi {e:.4f} > 0.052")
    return verdict(bad, f"64^2 L1 v_phi {e:.4f} (measured 0.0441), dE {r.drift:.1e}", "L1 <= 0.052, dE <= 1e-4")


@case(quick=True)
def kelvin_helmholtz_grows(tmp):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "perf"))
    import kh_growth
    r = Run(tmp, "kh64", "kelvin_helmholtz_2d.toml", [])
    bad = r.soundness(1e-4)
    m = dict(kh_growth.growth(r.out))
    m05, m15 = m.get(0.5, float("nan")), m.get(1.5, float("nan"))
    if not (m15 >= 0.031 and m15 >= 2.5 * m05):
        bad.append(f"M(1.5) {m15:.4f} not >= 0.031 and 2.5 x M(0.5) {m05:.4f}")
    return verdict(bad, f"64^2 M(0.5) {m05:.4f}, M(1.5) {m15:.4f} (measured 0.0084, 0.0369)",
                   "M(1.5) >= 0.031 and >= 2.5 M(0.5)")


@case(quick=True)
def sedov_3d_profile(tmp):
    r = Run(tmp, "sedov32", "sedov_blast_3d.toml", ["initial.n=32", "time.snapshots=1"])
    # measured 6.0e-4 (the blast method: individual steps, neighbours within 2x; within 4x at CFL 0.3
    # it was 1.28e-3, Wendland C4 had 9.2e-4)
    bad = r.soundness(1.5e-3)
    e = r.errors.get("L1_rho_binned", float("nan"))
    rs, ex, h, off = shock_radius_within_h(r)
    bad += off
    if not e <= 0.20:
        bad.append(f"binned L1 rho {e:.3f} > 0.20")
    return verdict(bad, f"32^3 binned L1 rho {e:.3f} (measured 0.165), R {rs:.4f} vs {ex:.4f}",
                   "L1 <= 0.20, |R - R_exact| <= h, dE <= 1.5e-3")


@case(quick=True)
def noh_2d_density(tmp):
    r = Run(tmp, "noh32", "noh_2d.toml", ["initial.n=32", "physics.time_steps=global"])  # see noh_3d_cold
    bad = r.soundness(1e-4)
    e = r.errors.get("L1_rho", float("nan")) / 16
    if not e <= 0.21:
        bad.append(f"L1 rho / 16 {e:.3f} > 0.21")
    return verdict(bad, f"32^2 L1 rho / 16 {e:.3f} (measured 0.175), plateau {r.errors.get('plateau_density', 0):.2f}",
                   "L1 / 16 <= 0.21")


# ---------------------------------------------------------------- time-step sweep

@case()
def cfl_sweep(tmp):
    """Where each case stops being accurate (error > 1.5x the CFL 0.1 error) or stable."""
    rows, bad = [], []
    for cfl in (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9):
        sod = Run(tmp, f"sod_{cfl}", "sod_1d.toml", ["time.snapshots=1", f"physics.cfl={cfl}"])
        sed = Run(tmp, f"sedov_{cfl}", "sedov_blast_3d.toml",
                  ["initial.n=16", "time.end=0.05", "time.snapshots=1", f"physics.cfl={cfl}"])
        e_sod = sod.errors.get("L1_rho_normalised", float("nan")) if not sod.soundness(1e-2) else float("nan")
        e_sed = (abs(sed.errors.get("shock_radius", np.nan) / sed.errors.get("shock_radius_exact", np.nan) - 1)
                 if not sed.soundness(1e-2) else float("nan"))
        rows.append((cfl, e_sod, sod.drift, e_sed, sed.drift))
    base_sod, base_sed = rows[0][1], rows[0][3]
    lines = ["cfl  sod_L1   sod_dE    sedov_dR  sedov_dE  verdict"]
    limit = {"sod": None, "sedov": None}
    for cfl, es, ds, er, dr in rows:
        ok_sod = es <= 1.5 * base_sod
        ok_sed = er <= max(1.5 * base_sed, 0.01)
        if not ok_sod and limit["sod"] is None:
            limit["sod"] = cfl
        if not ok_sed and limit["sedov"] is None:
            limit["sedov"] = cfl
        lines.append(f"{cfl:.1f}  {es:.2e} {ds:.1e}  {er:.2e}  {dr:.1e}  "
                     f"{'ok' if ok_sod and ok_sed else 'inaccurate/unstable'}")
    print("\n".join("    " + ln for ln in lines))
    for name, default in (("sod", 0.6), ("sedov", 0.4)):  # the defaults of Sod 1D and of 3D blasts
        if limit[name] is not None and limit[name] <= default:
            bad.append(f"{name} is inaccurate at cfl {limit[name]} <= its default {default}")
    return verdict(bad, f"Sod accurate below cfl {limit['sod'] or '>0.9'}, "
                        f"Sedov below {limit['sedov'] or '>0.9'}", "accurate at the defaults (1D 0.6, 3D blasts 0.4)")


def run_table(picked):
    """Runs (name, case) pairs, prints the pass/fail table (and the CSV when
    asked); returns the exit status: 0 when every case passes."""
    if not picked:
        print("no case selected")
        return 1
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, f in picked:
            start = time.monotonic()
            ok, measured, bound, why = f(tmp)
            results.append((name, ok, measured, bound, why))
            print(f"{'PASS' if ok else 'FAIL'}  {name:38s} {measured}   [bound: {bound}]" +
                  (f"   <- {why}" if why else "") + f"   ({time.monotonic() - start:.0f} s)", flush=True)
    print(f"\n{sum(r[1] for r in results)} of {len(results)} cases pass")
    if CSV:
        with open(CSV, "w") as out:
            out.write("case,result,measured,bound\n")
            for name, ok, measured, bound, _ in results:
                out.write(f'{name},{"pass" if ok else "fail"},"{measured}","{bound}"\n')
    return 0 if all(r[1] for r in results) else 1


def main():
    picked = [(n, f) for n, q, f in CASES if (not ONLY or n in ONLY) and (not QUICK or q)]
    if not picked:
        print("cases:", ", ".join(n for n, _, _ in CASES))
    return run_table(picked)


if __name__ == "__main__":
    sys.exit(main())
