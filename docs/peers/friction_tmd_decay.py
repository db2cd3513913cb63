#!/usr/bin/env python3
"""Why a friction TMD's decay runs below the damping of its periodic orbit near the lock-up
(issue 32), in a model that shares no code with cabledamp.

Two degrees of freedom, nondimensional: the cable's mode 1 (unit modal mass and frequency,
the TMD at its antinode) and a TMD of mass ratio m on a spring k = m·ν², with a friction
element of slip force F in parallel with the spring. Locked, the mass moves with the cable
and the element carries m·ω²·A, so F = m puts the lock-up near A = 1.

- full: the friction force F·tanh(ż/ε) (ε = 1e-5), LSODA at rtol 1e-10;
- frozen: the damped mode of the first harmonic at each amplitude (dashpot 4F/(πωZ) at the
  mode's own stroke Z, a fixed point), the prediction a periodic-orbit study makes;
- quasi-linear: the same dashpot in the time domain, its Z the stroke's running amplitude
  hypot(z, ż/ω);
- first-order lag: the frozen mode corrected to first order in the rate at which it changes
  along the decay (lag_ratio).

Released in the frozen mode at A = 8 and read per cycle by the energy (δ = ln E_k/E_k+1,
ζ = δ/√(16π² + δ²)), each cycle against the frozen mode at the same time-averaged energy.
Far above the lock-up all three agree; towards it the decay is slower than the frozen mode
(−5 % at 2.2×, −12 % at 1.4×), the quasi-linear model two thirds of that: the decay falls
faster than the mode's shape can follow (the stroke lags), a transient that no periodic
orbit holds. `cargo bench --bench amplitude_accuracy`'s friction TMD shows the same sign and
size against cabledamp's own time domain (docs/mr-and-simulation.md).

    pip install numpy scipy; python3 docs/peers/friction_tmd_decay.py

It prints the table above and a check of the lag term alone on a dashpot given in time.
"""

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

MASS = 0.02
TUNING = 0.93
STIFFNESS = MASS * TUNING**2
SLIP = MASS * 1.0
EPS = 1e-5
M = np.diag([1.0, MASS])
K = np.array([[1 + STIFFNESS, -STIFFNESS], [-STIFFNESS, STIFFNESS]])


def first_order(c):
    """The state matrix in (q, y, q', y') with a dashpot c between cable and mass."""
    C = np.array([[c, -c], [-c, c]])
    return np.block(
        [[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]]
    )


def frozen(a):
    """The cable's damped mode of the first harmonic at cable amplitude a: (ζ, s, v, e), v in
    (q, y, q', y') with q = 1, e its time-averaged energy per a²."""
    z = 2.0 * a
    for _ in range(2000):
        ev, vecs = np.linalg.eig(first_order(4 * SLIP / (np.pi * 1.0 * z)))
        up = [i for i in range(4) if ev[i].imag > 0]
        i = min(up, key=lambda i: abs(vecs[1, i] / vecs[0, i]))
        w = ev[i].imag
        ev, vecs = np.linalg.eig(first_order(4 * SLIP / (np.pi * w * z)))
        i = min(up, key=lambda i: abs(vecs[1, i] / vecs[0, i]))
        v = vecs[:, i] / vecs[0, i]
        z_new = abs(v[1] - v[0]) * a
        if abs(z_new - z) < 1e-13 * a:
            break
        z = 0.8 * z + 0.2 * z_new
    s = ev[i]
    w2 = abs(s) ** 2
    e = 0.25 * (w2 + 1 + MASS * w2 * abs(v[1]) ** 2 + STIFFNESS * abs(v[1] - 1) ** 2)
    return -s.real / abs(s), s, v, e


def modes_at(c):
    """Every eigenvalue of the state matrix at dashpot c, its right eigenvectors (q = 1) and
    left ones (u_i·v_i = 1)."""
    a = first_order(c)
    ev, right = np.linalg.eig(a)
    evl, left = np.linalg.eig(a.T)
    right = right / right[0, :]
    left = left[:, [int(np.argmin(abs(evl - e))) for e in ev]]
    for i in range(4):
        left[:, i] = left[:, i] / (left[:, i] @ right[:, i])
    return ev, right, left


def lag_ratio(a):
    """The decay's ζ over the frozen mode's at amplitude a, to first order in the rate at
    which the mode changes: the amplitude of mode k decays at σ_A with σ_A·(1 + Re u_k·v_k')
    = σ (v' = dv/d ln A), the other modes j answer quasi-steadily, c_j = −u_j·v_k'·σ_A/(s_k −
    s_j), and their part of the stroke changes the dashpot 4F/(πωZ) and with it σ; the
    energy per amplitude² changes by g = d ln e/d ln A."""

    def at(amplitude):
        _, s, v, e = frozen(amplitude)
        c = 4 * SLIP / (np.pi * s.imag * abs(v[1] - v[0]) * amplitude)
        ev, right, left = modes_at(c)
        k = int(np.argmin(abs(ev - s)))
        return c, ev, right, left, k, e

    h = 1e-4
    c, ev, right, left, k, e = at(a)
    _, _, rp, _, kp, ep = at(a * np.exp(h))
    _, _, rm, _, km, em = at(a * np.exp(-h))
    dv = (rp[:, kp] - rm[:, km]) / (2 * h)
    g = (np.log(ep) - np.log(em)) / (2 * h)
    s = ev[k]
    own = (left[:, k] @ dv).real
    stroke = right[1, k] - 1
    others = sum(-(left[:, j] @ dv) / (s - ev[j]) * (right[1, j] - 1) / stroke
                 for j in range(4) if j != k)
    dc = 1e-6 * c
    up, down = modes_at(c + dc)[0], modes_at(c - dc)[0]
    ds_dc = (up[np.argmin(abs(up - s))] - down[np.argmin(abs(down - s))]).real / (2 * dc)
    sigma_a = s.real / (1 + own + ds_dc * c * others.real)
    return sigma_a * (1 + g / 2) / s.real


def energy(x):
    q, qd, y, yd = x
    return 0.5 * qd**2 + 0.5 * q**2 + 0.5 * MASS * yd**2 + 0.5 * STIFFNESS * (y - q) ** 2


def full(_, x):
    q, qd, y, yd = x
    z, zd = y - q, yd - qd
    f = SLIP * np.tanh(zd / EPS)
    return [qd, -q + STIFFNESS * z + f, yd, (-STIFFNESS * z - f) / MASS]


def quasi_linear(w):
    def rhs(_, x):
        q, qd, y, yd = x
        z, zd = y - q, yd - qd
        f = 4 * SLIP / (np.pi * w * max(np.hypot(z, zd / w), 1e-12)) * zd
        return [qd, -q + STIFFNESS * z + f, yd, (-STIFFNESS * z - f) / MASS]

    return rhs


def per_cycle(energies):
    d = np.log(energies[:-1] / energies[1:])
    return d / np.sqrt(16 * np.pi**2 + d * d)


def main():
    a0 = 8.0
    _, s0, v0, e0 = frozen(a0)
    r = (a0 * v0).real
    x0 = [r[0], r[2], r[1], r[3]]
    period = 2 * np.pi / s0.imag
    times = np.arange(81) * period

    def run(rhs):
        sol = solve_ivp(rhs, (0, times[-1]), x0, t_eval=times, method="LSODA",
                        rtol=1e-10, atol=1e-13, max_step=0.01)
        return np.array([energy(sol.y[:, k]) for k in range(sol.y.shape[1])])

    e_full, e_quasi = run(full), run(quasi_linear(s0.imag))
    scale = e0 * a0**2 / e_full[0]
    z_full, z_quasi = per_cycle(e_full), per_cycle(e_quasi)
    print("| A (lock-up ≈ 1) | frozen mode ζ | full decay | quasi-linear | first-order lag |")
    print("|---|---|---|---|---|")
    for k in range(0, len(z_full), 3):
        target = scale * np.sqrt(e_full[k] * e_full[k + 1])
        try:
            a = brentq(lambda a: frozen(a)[3] * a * a - target, 1.0001, 1.5 * a0)
        except ValueError:
            break
        if a < 1.15:
            break
        zeta = frozen(a)[0]
        print(f"| {a:.2f} | {zeta:.5f} | {z_full[k]:.5f} ({z_full[k] / zeta - 1:+.1%}) "
              f"| {z_quasi[k]:.5f} ({z_quasi[k] / zeta - 1:+.1%}) | {lag_ratio(a) - 1:+.1%} |")


def prescribed():
    """The lag term alone, on a dashpot given in time, C = C0·e^{βt}: the energy's decay
    rate per cycle against σ_A + ½·(d ln e/dC)·Ċ, σ_A = Re s − Re(u·dv/dC)·Ċ."""
    c0, beta = 0.002, 0.01

    def mode(c):
        ev, right, left = modes_at(c)
        up = [i for i in range(4) if ev[i].imag > 0]
        i = min(up, key=lambda i: abs(right[1, i]))
        w2 = abs(ev[i]) ** 2
        v = right[:, i]
        e = 0.25 * (w2 + 1 + MASS * w2 * abs(v[1]) ** 2 + STIFFNESS * abs(v[1] - 1) ** 2)
        return ev[i], v, left[:, i], e

    def state_energy(x):  # x in (q, y, q', y')
        return 0.5 * (x[2] ** 2 + x[0] ** 2 + MASS * x[3] ** 2 + STIFFNESS * (x[1] - x[0]) ** 2)

    s0, v0, _, _ = mode(c0)
    period = 2 * np.pi / s0.imag
    samples = 200
    t = np.linspace(0, 40 * period, 40 * samples + 1)
    sol = solve_ivp(lambda t, x: first_order(c0 * np.exp(beta * t)) @ x, (0, t[-1]), v0.real,
                    t_eval=t, rtol=1e-11, atol=1e-14)
    e = np.array([state_energy(sol.y[:, k]) for k in range(sol.y.shape[1])])
    mean = np.array([e[k * samples:(k + 1) * samples].mean() for k in range(40)])
    print("\n| C | frozen σ | measured | first order |")
    print("|---|---|---|---|")
    for k in range(1, 38, 4):
        c = c0 * np.exp(beta * (k + 1) * period)  # the centre of cycles k and k + 1
        s, _, u, _ = mode(c)
        (_, vp, _, ep), (_, vm, _, em) = mode(c * (1 + 1e-4)), mode(c * (1 - 1e-4))
        rate = beta * c
        sigma_a = s.real - (u @ ((vp - vm) / (2e-4 * c))).real * rate
        predicted = sigma_a + 0.5 * (np.log(ep) - np.log(em)) / (2e-4 * c) * rate
        measured = 0.5 * np.log(mean[k + 1] / mean[k]) / period
        print(f"| {c:.5f} | {s.real:+.6f} | {measured:+.6f} | {predicted:+.6f} |")


if __name__ == "__main__":
    main()
    prescribed()
