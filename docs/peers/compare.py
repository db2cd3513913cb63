#!/usr/bin/env python3
"""cabledamp's measurement side against independent peers (issue 30), on the same data.

1. Ambient SSI: a record synthesised here (three modes under white noise, exact
   discretisation of each mode, 5 % measurement noise, four channels, one hour at 100 Hz) is
   identified by `cabledamp identify modes --method ssi` and by KOMA's covariance-driven SSI
   (koma-python, Kvåle et al., NTNU: koma.oma.covssi + find_stable_poles), against the
   modes it was made from.
2. Tension: the natural frequencies of a clamped tensioned beam, from its frequency
   equation solved here (2αβ(1 − cosh αL·cos βL) + (α² − β²)·sinh αL·sin βL = 0), with
   0.1 % noise, are fitted by `cabledamp identify tension --estimate tension,bending` and by
   scipy.optimize.least_squares on the same equation.

Needs numpy, scipy and koma-python (`pip install numpy scipy koma-python`) and a built
binary (`cargo build --release`). Run from the repository root:

    python3 docs/peers/compare.py            # prints the tables docs/testing.md records
"""

import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq, least_squares

BIN = os.environ.get("CABLEDAMP", "target/release/cabledamp")


def cabledamp(*args):
    out = subprocess.run([BIN, *args], capture_output=True, text=True)
    if out.returncode not in (0, 1):
        sys.exit(f"cabledamp {' '.join(args)}: exit {out.returncode}\n{out.stderr}")
    return json.loads(out.stdout)


# ---------------------------------------------------------------------------------------
# 1. Ambient SSI
# ---------------------------------------------------------------------------------------

MODES = [(1.13, 0.010), (2.26, 0.015), (3.39, 0.020)]  # Hz, ζ: the 93 m stay's first three
POSITIONS = [0.1, 0.25, 0.4, 0.5]  # x/L of the four channels
FS, SECONDS, NOISE = 100.0, 3600.0, 0.05


def ambient(seed=30):
    """Displacements of the channels: each mode q'' + 2ζωq' + ω²q = w(t) under white noise
    (unit spectral density), discretised exactly (Van Loan), seen through sin(nπx/L)."""
    rng = np.random.default_rng(seed)
    n = int(SECONDS * FS)
    dt = 1.0 / FS
    y = np.zeros((n, len(POSITIONS)))
    for j, (f, zeta) in enumerate(MODES):
        w = 2 * np.pi * f
        a = np.array([[0.0, 1.0], [-w * w, -2 * zeta * w]])
        b = np.array([[0.0], [1.0]])
        # Van Loan: the transition and the covariance of the integrated noise over dt.
        m = np.block([[-a, b @ b.T], [np.zeros((2, 2)), a.T]]) * dt
        e = expm(m)
        phi = e[2:, 2:].T
        q = phi @ e[:2, 2:]
        chol = np.linalg.cholesky(q + 1e-30 * np.eye(2))
        x = np.zeros(2)
        noise = rng.standard_normal((n, 2)) @ chol.T
        qs = np.empty(n)
        for k in range(n):
            x = phi @ x + noise[k]
            qs[k] = x[0]
        shape = np.sin((j + 1) * np.pi * np.array(POSITIONS))
        y += np.outer(qs, shape)
    y += NOISE * y.std(axis=0) * rng.standard_normal(y.shape)
    return y


def koma_ssi(y, bands):
    from koma import oma

    lambd, phi, orders = oma.covssi(y, FS, 40, np.arange(2, 62, 2), showinfo=False)
    lambd_stab, _, _, _ = oma.find_stable_poles(
        lambd, phi, orders, 4, stabcrit={"freq": 0.01, "damping": 0.05, "mac": 0.02},
        valid_range={"freq": [0, np.inf], "damping": [0, 0.2], "mpc": [0, 1]},
    )
    f = np.abs(lambd_stab) / (2 * np.pi)
    z = -np.real(lambd_stab) / np.abs(lambd_stab)
    out = []
    for lo, hi in bands:
        pick = (f > lo) & (f < hi)
        out.append((np.median(f[pick]), np.median(z[pick]), int(pick.sum())) if pick.any() else None)
    return out


def ssi_comparison(tmp):
    y = ambient()
    path = os.path.join(tmp, "ambient.csv")
    t = np.arange(len(y)) / FS
    names = ",".join(f"v_{x * 93:.2f}m" for x in POSITIONS)
    np.savetxt(path, np.column_stack([t, y]), delimiter=",", header="time_s," + names,
               comments="", fmt="%.9g")
    ours = cabledamp("identify", "modes", path, "--method", "ssi", "--quantity", "displacement",
                     "--band", "0.5:5", "--json")["modes"]
    bands = [(0.9 * f, 1.1 * f) for f, _ in MODES]
    theirs = koma_ssi(y, bands)
    print("## Ambient SSI: one hour at 100 Hz, 4 channels, 5 % noise\n")
    print("| mode | made f Hz | ζ % | cabledamp f | ζ % | KOMA covssi f | ζ % (stable poles) |")
    print("|---|---|---|---|---|---|---|")
    for j, ((f, z), (lo, hi)) in enumerate(zip(MODES, bands)):
        m = next((m for m in ours if lo < m["frequency_hz"] < hi), None)
        k = theirs[j]
        mine = f"{m['frequency_hz']:.4f} | {100 * m['zeta']:.3f} ± {100 * m['zeta_std']:.3f}" if m else "— | —"
        peer = f"{k[0]:.4f} | {100 * k[1]:.3f} ({k[2]})" if k else "— | —"
        print(f"| {j + 1} | {f:.4f} | {100 * z:.3f} | {mine} | {peer} |")
    print()


# ---------------------------------------------------------------------------------------
# 2. Tension and flexural rigidity
# ---------------------------------------------------------------------------------------

L, M = 93.0, 114.09
TRUE_T, TRUE_EI = 5.017e6, 4.0e6


def clamped_beam(t, ei, count):
    """The first `count` natural frequencies (Hz) of a clamped tensioned beam."""

    def g(w):
        a2 = (t + np.sqrt(t * t + 4 * ei * M * w * w)) / (2 * ei)
        b2 = a2 - t / ei
        al, be = np.sqrt(a2) * L, np.sqrt(b2) * L
        a, b = np.sqrt(a2), np.sqrt(b2)
        # Divided by cosh αL: finite for any ξ = L√(T/EI).
        return 2 * a * b * (1 / np.cosh(al) - np.cos(be)) + (a2 - b2) * np.tanh(al) * np.sin(be)

    w1 = np.pi / L * np.sqrt(t / M)
    grid = np.linspace(0.5 * w1, (count + 1.5) * w1 * (1 + 0.05 * count), 20000 * count)
    vals = g(grid)
    roots = [brentq(g, grid[k], grid[k + 1]) for k in range(len(grid) - 1)
             if np.sign(vals[k]) != np.sign(vals[k + 1])]
    return np.array(roots[:count]) / (2 * np.pi)


def tension_comparison(tmp):
    rng = np.random.default_rng(2006)
    exact = clamped_beam(TRUE_T, TRUE_EI, 6)
    measured = exact * (1 + 1e-3 * rng.standard_normal(exact.size))
    case = os.path.join(tmp, "beam.toml")
    with open(case, "w") as fh:
        fh.write(f"[cable]\nlength_m = {L}\nmass_per_m = {M}\ntension_n = 4.5e6\n"
                 "axial_stiffness_n = 1.0\ndiameter_m = 0.225\n"
                 "flexural_rigidity_n_m2 = 3.0e6\nends = \"clamped\"\n")
    freqs = ",".join(f"{f:.9g}" for f in measured)
    # The noise's standard deviation, stated: 0.1 % of each frequency.
    sigma = 1e-3 * measured
    ours = cabledamp("identify", "tension", case, "--frequencies-hz", freqs, "--mode-numbers",
                     "1,2,3,4,5,6", "--frequency-std-hz", ",".join(f"{s:.9g}" for s in sigma),
                     "--estimate", "tension,bending", "--json")
    exact_ours = cabledamp("identify", "tension", case, "--frequencies-hz",
                           ",".join(f"{f:.12g}" for f in exact), "--mode-numbers", "1,2,3,4,5,6",
                           "--estimate", "tension,bending", "--json")
    # scipy on the same equation and frequencies, the same weights 1/σ, in ln T and ln EI;
    # σ stated, so the covariance is (JᵀJ)⁻¹ of the weighted residuals, unscaled.
    fit = least_squares(lambda p: (clamped_beam(np.exp(p[0]), np.exp(p[1]), 6) - measured) / sigma,
                        x0=[np.log(4.5e6), np.log(3.0e6)], xtol=1e-14, ftol=1e-14, gtol=1e-14)
    cov = np.linalg.inv(fit.jac.T @ fit.jac)
    t_sp, ei_sp = np.exp(fit.x)
    taut = [4 * M * L * L * (f / n) ** 2 for n, f in enumerate(measured, 1)]
    print("## Tension and flexural rigidity: clamped beam, 6 modes, 0.1 % noise\n")
    print(f"The beam's frequencies (Hz), exact: {', '.join(f'{f:.5f}' for f in exact)}\n")
    print("| method | T kN | std kN | EI kN·m² | std kN·m² |")
    print("|---|---|---|---|---|")
    print(f"| made with | {TRUE_T / 1e3:.2f} | | {TRUE_EI / 1e3:.1f} | |")
    print(f"| cabledamp, exact frequencies | {exact_ours['tension_n'] / 1e3:.4f} | | "
          f"{exact_ours['flexural_rigidity_n_m2'] / 1e3:.3f} | |")
    print(f"| cabledamp | {ours['tension_n'] / 1e3:.2f} | {ours['tension_std_n'] / 1e3:.2f} | "
          f"{ours['flexural_rigidity_n_m2'] / 1e3:.1f} | "
          f"{ours['flexural_rigidity_std_n_m2'] / 1e3:.1f} |")
    print(f"| scipy least_squares | {t_sp / 1e3:.2f} | {t_sp * np.sqrt(cov[0, 0]) / 1e3:.2f} | "
          f"{ei_sp / 1e3:.1f} | {ei_sp * np.sqrt(cov[1, 1]) / 1e3:.1f} |")
    print(f"| taut string per mode | {min(taut) / 1e3:.0f} … {max(taut) / 1e3:.0f} | | | |")
    print()


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        tension_comparison(tmp)
        ssi_comparison(tmp)
