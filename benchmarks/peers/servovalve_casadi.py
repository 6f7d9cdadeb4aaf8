"""The benchmark's peer: the servovalve of Fig. 4 written by hand in CasADi, the way an engineer
who wants speed in Python would. The equations of shared/docs/servovalve-model.md (those of
benchmarks/handwritten_servovalve.py), as a DAE: the five states, and the loop's four tears and
the spring force `Fz` as algebraic variables, integrated by IDAS (rtol 1e-6) in two segments
(the ramp's corner at `tstep` is hit exactly).

    python benchmarks/peers/servovalve_casadi.py          # both curves of Fig. 4, timed
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import handwritten_servovalve as hw  # noqa: E402  (the parameters and the fluid law)


def model():
    """(dae dict, the output function of (x, z, p)): states I, om, th1, v, z; algebraic h,
    qn1, qn2, p9, Fz; parameters Uamp, dr2, dr3, dnoz1, dnoz2, t (time, as a parameter of the
    segment's ramp)."""
    x = ca.SX.sym("x", 5)
    alg = ca.SX.sym("alg", 5)
    p = ca.SX.sym("p", 5)  # Uamp, dr2, dr3, dnoz1, dnoz2
    t = ca.SX.sym("t")
    I, om, th1, v, z = ca.vertsplit(x)
    h, qn1, qn2, p9, Fz = ca.vertsplit(alg)
    Uamp, dr2, dr3, dnoz1, dnoz2 = ca.vertsplit(p)

    def rho(pr):
        return hw.rho0 * (1 + pr / (hw.Af * pr + hw.Bf))

    def nue(pr):
        return hw.nue0 * (1 + hw.knue * pr)

    def drop(area, length, mu, q, p_up):
        r, n = rho(p_up), nue(p_up)
        return (hw.AL * length * n * r * math.pi / area**2 / 8 * q
                + r / 2 / (mu * area) ** 2 * q * ca.fabs(q))

    def resistor(k, q, p_up, d=None):
        area = math.pi * (d if d is not None else hw.dr[k]) ** 2 / 4
        return drop(area, hw.lr[k], hw.mu[k], q, p_up)

    def nozzle(q, gap, p_up, d):
        return drop(math.pi * d * gap, hw.lrn, hw.munoz, q, p_up)

    th2 = th1 - h / (hw.l1 - hw.ltu)
    q1 = qn1 + qn2
    p2 = hw.p1 - resistor(1, q1, hw.p1)
    p3 = p2 - resistor(2, qn1, p2, dr2)
    p4 = p2 - resistor(3, qn2, p2, dr3)
    p7 = p3 - resistor(6, qn1, p3)
    p8 = p4 - resistor(7, qn2, p4)
    Anoz = math.pi * dnoz1**2 / 4  # the jet area of nozzle 1 (the spec's Anoz)
    Fhd = (p7 - p8) * Anoz + (rho(p7) * qn1 * ca.fabs(qn1) - rho(p8) * qn2 * ca.fabs(qn2)) / Anoz
    Thd = hw.ltu * Fhd
    Tz = hw.ltu * Fz
    x1 = hw.bend * (hw.ktm * I - Fz * hw.ltu - Thd)
    x2 = hw.bend * (Tz + Thd)
    residuals = ca.vertcat(
        p7 - p9 - nozzle(qn1, hw.hsymm - h, p7, dnoz1),
        p8 - p9 - nozzle(qn2, hw.hsymm + h, p8, dnoz2),
        p9 - hw.p10 - resistor(8, qn1 + qn2, p9),
        th2 - hw.ltu / (2 * hw.E * hw.Jtu) * (Tz + Thd),
        Fz - hw.cz * (z + hw.lsp * (th1 - th2) - (x1 - x2)),
    )
    U = Uamp * ca.fmin(ca.fmax(t / hw.tstep, 0), 1)
    ode = ca.vertcat(
        (U - hw.koe * om - hw.R * I) / hw.L,
        ((hw.ktm * I - hw.ltu * Fz - Thd) / 2 - hw.bvr * om - (hw.ctu - hw.ctm) * th1)
        / (hw.Itm + hw.Imfl),
        om,
        (hw.A * (p3 - p4) - hw.Ffr * ca.tanh(v / hw.vf) - hw.hsp * v - Fz) / hw.msp,
        v,
    )
    return {"x": x, "z": alg, "p": p, "t": t, "ode": ode, "alg": residuals}


DEFAULT = [8.0, hw.dr[2], hw.dr[3], hw.dnoz, hw.dnoz]
ALG0 = [0.0, 4e-6, 4e-6, hw.p10, 0.0]


def integrators(stop=0.06, every=1e-4):
    """Two IDAS integrators, over the ramp and after it, on the output grid."""
    dae = model()
    opts = {"abstol": 1e-9, "reltol": 1e-6}
    n_ramp = int(round(hw.tstep / every))
    n_rest = int(round((stop - hw.tstep) / every))
    ramp = ca.integrator("ramp", "idas", dae, 0, np.linspace(0, hw.tstep, n_ramp + 1)[1:], opts)
    # the second segment starts where the first ended, consistent already
    rest = ca.integrator("rest", "idas", dae, hw.tstep,
                         np.linspace(hw.tstep, stop, n_rest + 1)[1:], {**opts, "calc_ic": False})
    return ramp, rest


def simulate(ramp, rest, parameters):
    """The spool position z over the grid (without t = 0), for one set of parameters."""
    first = ramp(x0=np.zeros(5), z0=ALG0, p=parameters)
    x_end = first["xf"][:, -1]
    z_end = first["zf"][:, -1]
    second = rest(x0=x_end, z0=z_end, p=parameters)
    return np.hstack([np.array(first["xf"][4, :]), np.array(second["xf"][4, :])]).ravel()


def monte_carlo(members=1000, threads=2, seed=1, stop=0.06, every=1e-3):
    """The 1,000-member study of benchmarks/specs/fig4_variants.spec (8 V; R2, R3 and the
    nozzles' diameters scattered by 2 %), members mapped over threads, each with its own steps."""
    ramp, rest = integrators(stop, every)
    rng = np.random.default_rng(seed)
    P = np.vstack([np.full(members, 8.0),
                   rng.normal(hw.dr[2], 0.02 * hw.dr[2], members),
                   rng.normal(hw.dr[3], 0.02 * hw.dr[3], members),
                   rng.normal(hw.dnoz, 0.02 * hw.dnoz, members),
                   rng.normal(hw.dnoz, 0.02 * hw.dnoz, members)])
    ramp_map = ramp.map(members, "thread", threads)
    rest_map = rest.map(members, "thread", threads)
    first = ramp_map(x0=np.zeros((5, members)), z0=np.tile(np.array(ALG0)[:, None], members), p=P)
    n = first["xf"].shape[1] // members
    xf = np.array(first["xf"]).reshape(5, members, n)[:, :, -1]
    zf = np.array(first["zf"]).reshape(5, members, n)[:, :, -1]
    second = rest_map(x0=xf, z0=zf, p=P)
    return np.array(second["xf"]).reshape(5, members, -1)[4]


if __name__ == "__main__":
    began = time.perf_counter()
    ramp, rest = integrators()
    built = time.perf_counter() - began
    for Uamp in (2.0, 8.0):
        start = time.perf_counter()
        z = simulate(ramp, rest, [Uamp] + DEFAULT[1:])
        print(f"Uamp = {Uamp:g} V: z(end) = {z[-1]:.6g} m, {time.perf_counter() - start:.4f} s")
    print(f"built in {built:.3f} s")
    start = time.perf_counter()
    monte_carlo()
    print(f"Monte Carlo, 1000 members: {time.perf_counter() - start:.2f} s")
