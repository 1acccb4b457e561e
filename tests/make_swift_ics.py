#!/usr/bin/env python3
"""Initial conditions written the way SWIFT's example generators (makeIC.py)
write them: the box starts at 0, /Header with BoxSize, NumPart_*, MassTable,
Flag_Entropy_ICs, Dimension; /PartType0 Coordinates in float64 (N x 3),
Velocities, Masses, SmoothingLength and InternalEnergy in float32,
ParticleIDs in uint64; a /Units group. The layouts follow ksph's built-in
scenes, so that a run from the file can be held against the built-in run.

  /usr/bin/python3 tests/make_swift_ics.py sod|sedov|kh OUT.hdf5 N
"""
import sys

import h5py
import numpy as np


def write(path, x, v, m, h, u, box, dim, extra=None):
    n = len(m)
    with h5py.File(path, "w") as f:
        g = f.create_group("Header")
        g.attrs["BoxSize"] = np.array(box, dtype="d") if len(box) > 1 else float(box[0])
        g.attrs["NumPart_Total"] = np.array([n, 0, 0, 0, 0, 0], dtype="u4")
        g.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype="u4")
        g.attrs["NumPart_ThisFile"] = np.array([n, 0, 0, 0, 0, 0], dtype="u4")
        g.attrs["Time"] = 0.0
        g.attrs["NumFilesPerSnapshot"] = 1
        g.attrs["MassTable"] = np.zeros(6)
        g.attrs["Flag_Entropy_ICs"] = 0
        g.attrs["Dimension"] = dim
        units = f.create_group("Units")
        for k, key in [("length", "U_L"), ("mass", "U_M"), ("time", "U_t"), ("current", "U_I"),
                       ("temperature", "U_T")]:
            units.attrs[f"Unit {k} in cgs ({key})"] = 1.0
        p = f.create_group("PartType0")
        xx = np.zeros((n, 3))
        xx[:, :dim] = x
        vv = np.zeros((n, 3), dtype="f")
        vv[:, :dim] = v
        p.create_dataset("Coordinates", data=xx)
        p.create_dataset("Velocities", data=vv)
        p.create_dataset("Masses", data=np.asarray(m, dtype="f"))
        p.create_dataset("SmoothingLength", data=np.asarray(h, dtype="f"))
        p.create_dataset("InternalEnergy", data=np.asarray(u, dtype="f"))
        p.create_dataset("ParticleIDs", data=np.arange(1, n + 1, dtype="u8"))
        for k, val in (extra or {}).items():
            p.create_dataset(k, data=val)


def lattice(n, dim):
    """(i + 1/2) / n on every axis of [0, 1)^dim, axis 0 fastest."""
    idx = np.indices((n,) * dim).reshape(dim, -1)[::-1].T  # columns: axis 0 fastest
    return (idx + 0.5) / n


def sod(path, n_left, gamma=1.4):
    """ksph's sod_1d: equal masses, 8x the spacing on the right, [0, 1)."""
    dl = 0.5 / n_left
    xl = (np.arange(n_left) + 0.5) * dl
    xr = 0.5 + (np.arange(n_left // 8) + 0.5) * 8 * dl
    x = np.concatenate([xl, xr])[:, None]
    rho = np.where(x[:, 0] < 0.5, 1.0, 0.125)
    P = np.where(x[:, 0] < 0.5, 1.0, 0.1)
    m = np.full(len(x), dl)
    write(path, x, np.zeros_like(x), m, m / rho, P / ((gamma - 1) * rho), [1.0], 1)


def sedov(path, n, gamma=5.0 / 3.0, E=1.0, P0=1e-5):
    """A lattice in [0, 1)^3, E in the particles nearest the centre (top hat, as
    SWIFT's SedovBlast_3D makeIC; the 8 around the centre of an even lattice)."""
    x = lattice(n, 3)
    N = len(x)
    m = np.full(N, 1.0 / N)
    u = np.full(N, P0 / ((gamma - 1) * 1.0))
    r = np.linalg.norm(x - 0.5, axis=1)
    inject = np.argsort(r, kind="stable")[: 8 if n % 2 == 0 else 1]
    u[inject] += E / (len(inject) * m[0])
    write(path, x, np.zeros_like(x), m, np.full(N, 1.2 / n), u, [1.0, 1.0, 1.0], 3)


def kh(path, n, gamma=5.0 / 3.0, P=2.5):
    """McNally, Lyra & Passy (2012) on a lattice in [0, 1)^2 (ksph's kelvin_helmholtz_2d)."""
    x = lattice(n, 2)
    y = x[:, 1]
    rho1, rho2, U1, U2, L, amp = 1.0, 2.0, 0.5, -0.5, 0.025, 0.01
    rm, um = 0.5 * (rho1 - rho2), 0.5 * (U1 - U2)
    rho = np.select([y < 0.25, y < 0.5, y < 0.75],
                    [rho1 - rm * np.exp((y - 0.25) / L), rho2 + rm * np.exp((0.25 - y) / L),
                     rho2 + rm * np.exp((y - 0.75) / L)], rho1 - rm * np.exp((0.75 - y) / L))
    vx = np.select([y < 0.25, y < 0.5, y < 0.75],
                   [U1 - um * np.exp((y - 0.25) / L), U2 + um * np.exp((0.25 - y) / L),
                    U2 + um * np.exp((y - 0.75) / L)], U1 - um * np.exp((0.75 - y) / L))
    v = np.stack([vx, amp * np.sin(4 * np.pi * x[:, 0])], axis=1)
    cell = 1.0 / (n * n)
    write(path, x, v, rho * cell, np.full(len(x), 1.5 / n), P / ((gamma - 1) * rho), [1.0, 1.0], 2)


if __name__ == "__main__":
    kind, out, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    {"sod": sod, "sedov": sedov, "kh": kh}[kind](out, n)
