"""The yardstick: the servovalve of Fig. 4 written by hand, the way an engineer without polesynth
would. Plain Python floats; the algebraic loop torn by hand to five variables (the flapper shift,
the two nozzle flows, the flapper chamber pressure and the spring force) and solved by Newton's
method with a finite-difference Jacobian; fixed-step RK4 at 5e-6 s.

The equations are those of shared/docs/servovalve-model.md, as in the specs.

    python benchmarks/handwritten_servovalve.py          # both curves of Fig. 4, timed
"""

from __future__ import annotations

import math
import sys
import time

# ---- parameters (SI) ----
E, ltu, l1, l2, dtu, ds = 2.1e11, 0.0075, 0.0105, 0.020, 0.0038, 0.003
ctm, ktm, R, L, bvr, Itm, Imfl, koe = 10.0, 3.0, 200.0, 0.05, 0.1, 2e-7, 3e-7, 2.3
AL, dnoz, hsymm, lrn, mu1, mu2, munoz = 75.0, 4e-4, 4e-5, 5e-4, 0.7, 0.63, 0.65
dr = {1: 2e-3, 2: 0.22e-3, 3: 0.22e-3, 6: 0.8e-3, 7: 0.8e-3, 8: 1.6e-3}
lr = {1: 5e-4, 2: 2e-4, 3: 2e-4, 6: 5e-4, 7: 5e-4, 8: 1e-3}
mu = {1: mu1, 2: mu2, 3: mu2, 6: mu1, 7: mu1, 8: mu1}
d1, d2, l3, Ffr, vf, hsp, msp, dz = 0.0005, 0.00119, 0.004, 0.4, 1e-3, 15.0, 1e-2, 8e-3
p1, p10 = 2.1e7, 1.5e6
tstep = 0.01

rho0, Af, Bf, nue0, knue = 870 / (1 + 8e-4 * 25), 12.0, 16.4e8, 32e-6, 3e-8

Jtu = math.pi * dtu**4 / 64 * (1 - (ds / dtu) ** 4)
ctu = 2 * E * Jtu / ltu
Jf = math.pi * (d1**4 + d1**3 * d2 + d1**2 * d2**2 + d1 * d2**3 + d2**4) / (5 * 64)
cz = 3 * E * Jf / (l2 - l3) ** 3
lsp = l1 + l2
A = math.pi * dz**2 / 4
Anoz = math.pi * dnoz**2 / 4
Ar = {k: math.pi * d**2 / 4 for k, d in dr.items()}
bend = ltu**2 / (3 * E * Jtu)


def rho(p):
    return rho0 * (1 + p / (Af * p + Bf))


def nue(p):
    return nue0 * (1 + knue * p)


def drop(k, q, p_up):
    """Pressure drop of resistor k at flow q, fluid properties at the upstream pressure."""
    r, n = rho(p_up), nue(p_up)
    return AL * lr[k] * n * r * math.pi / Ar[k] ** 2 / 8 * q + r / 2 / (mu[k] * Ar[k]) ** 2 * q * abs(q)


def nozzle_drop(q, gap, p_up):
    r, n = rho(p_up), nue(p_up)
    ac = math.pi * dnoz * gap
    return AL * lrn * n * r * math.pi / ac**2 / 8 * q + r / 2 / (munoz * ac) ** 2 * q * abs(q)


def loop(tears, I, th1, z):
    """The five residuals of the torn loop, and the quantities the derivatives need."""
    h, qn1, qn2, p9, Fz = tears
    th2 = th1 - h / (l1 - ltu)
    q2, q3 = qn1, qn2                      # the spool end chambers take no flow
    q1 = q2 + q3
    p2 = p1 - drop(1, q1, p1)
    p3 = p2 - drop(2, q2, p2)
    p4 = p2 - drop(3, q3, p2)
    p7 = p3 - drop(6, qn1, p3)
    p8 = p4 - drop(7, qn2, p4)
    Fhd = (p7 - p8) * Anoz + (rho(p7) * qn1 * abs(qn1) - rho(p8) * qn2 * abs(qn2)) / Anoz
    Thd = ltu * Fhd
    Tz = ltu * Fz
    x1 = bend * (ktm * I - Fz * ltu - Thd)
    x2 = bend * (Tz + Thd)
    residuals = (
        p7 - p9 - nozzle_drop(qn1, hsymm - h, p7),
        p8 - p9 - nozzle_drop(qn2, hsymm + h, p8),
        p9 - p10 - drop(8, qn1 + qn2, p9),
        th2 - ltu / (2 * E * Jtu) * (Tz + Thd),
        Fz - cz * (z + lsp * (th1 - th2) - (x1 - x2)),
    )
    return residuals, (Thd, p3 - p4)


TYPICAL = (1e-8, 1e-8, 1e-8, 1e5, 1e-3)  # scales of the tears, for the steps and the test


def solve(tears, I, th1, z):
    tears = list(tears)
    for _ in range(50):
        r, extra = loop(tears, I, th1, z)
        jac = [[0.0] * 5 for _ in range(5)]
        for j in range(5):
            step = 1e-7 * max(abs(tears[j]), TYPICAL[j])
            shifted = list(tears)
            shifted[j] += step
            rj, _ = loop(shifted, I, th1, z)
            for i in range(5):
                jac[i][j] = (rj[i] - r[i]) / step
        dx = gauss(jac, [-x for x in r])
        tears = [t + d for t, d in zip(tears, dx)]
        if max(abs(d) / s for d, s in zip(dx, TYPICAL)) < 1e-10:
            return tears, loop(tears, I, th1, z)[1]
    raise RuntimeError("the loop did not converge")


def gauss(a, b):
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            for k in range(c, n + 1):
                m[r][k] -= f * m[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (m[r][n] - sum(m[r][k] * x[k] for k in range(r + 1, n))) / m[r][r]
    return x


def simulate(Uamp, stop=0.06, h=5e-6, every=1e-4):
    state = [0.0, 0.0, 0.0, 0.0, 0.0]  # I, om, th1, v, z
    tears = [0.0, 4e-6, 4e-6, p10, 0.0]

    def derivatives(t, s):
        nonlocal tears
        I, om, th1, v, z = s
        U = Uamp * min(max(t / tstep, 0.0), 1.0)
        tears, (Thd, dp) = solve(tears, I, th1, z)
        Fz = tears[4]
        return [
            (U - koe * om - R * I) / L,
            ((ktm * I - ltu * Fz - Thd) / 2 - bvr * om - (ctu - ctm) * th1) / (Itm + Imfl),
            om,
            (A * dp - Ffr * math.tanh(v / vf) - hsp * v - Fz) / msp,
            v,
        ]

    steps = int(round(stop / h))
    per_sample = int(round(every / h))
    times, h_out, z_out = [0.0], [0.0], [0.0]
    for n in range(steps):
        t = n * h
        k1 = derivatives(t, state)
        k2 = derivatives(t + h / 2, [s + h / 2 * k for s, k in zip(state, k1)])
        k3 = derivatives(t + h / 2, [s + h / 2 * k for s, k in zip(state, k2)])
        k4 = derivatives(t + h, [s + h * k for s, k in zip(state, k3)])
        state = [s + h / 6 * (a + 2 * b + 2 * c + d) for s, a, b, c, d in zip(state, k1, k2, k3, k4)]
        if (n + 1) % per_sample == 0:
            times.append((n + 1) * h)
            h_out.append(tears[0])
            z_out.append(state[4])
    return times, h_out, z_out


if __name__ == "__main__":
    for Uamp in (2.0, 8.0):
        began = time.perf_counter()
        times, hs, zs = simulate(Uamp, stop=float(sys.argv[1]) if len(sys.argv) > 1 else 0.06)
        print(f"Uamp = {Uamp:g} V: z(end) = {zs[-1]:.6g} m, h(end) = {hs[-1]:.6g} m, "
              f"{time.perf_counter() - began:.1f} s")
