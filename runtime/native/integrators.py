"""The native backend's integrators, made from a model's CasADi functions: SUNDIALS over a run's
segments and over the scaled time of a stretch or an event's location, and the compiled fixed
steps of `euler` and `rk4` (Newton on the tears at every stage). Each made once a process.
"""

from __future__ import annotations

import numpy as np

from .functions import SOLVED, Native, members_of

# SUNDIALS' tolerances are the run's divided by this (see integrator())
ACCURACY = 2
# where the Newton iteration of a BDF step stops, as a fraction of the error test (SUNDIALS'
# defaults: 0.1 in CVODES, 0.33 in IDAS). A fast state that has settled (a lag of 1e-4 s at
# its input's value) is off by that iteration's error, a fraction of rtol of its value, which
# a relation reading its derivative ((u - y)/Td) magnifies: the MSL SlewRateLimiter's event
# moved 1.2e-6 s at rtol 1e-6 (LSODA's 2.7e-7), 3.3e-8 s with this. CVODES only: on IDAS it
# carries the iteration through a constraint whose states stop determining the others (a
# pendulum's y at the bottom), which its Newton failure at the default reports
NONLINEAR = 0.01
# the steps SUNDIALS takes toward one sample at most
MAX_STEPS = 100_000
# from this many states on, SUNDIALS solves its Newton iteration's linear systems by a Krylov
# method on the Jacobian's products with vectors (CasADi's forward mode), not by factoring the
# Jacobian: CasADi's sparse LU (CSparse) takes 3.6 s a factorization at 10,648 states of a 3-D
# heat block (98 s a run) where the Krylov method takes 0.25 s the whole run; 1-D chains
# factor cheaply, but at this size their products are as cheap as a factorization. BiCGStab,
# not GMRES: GMRES orthogonalizes each iteration against all before it, which at 1,000,000
# states of the heat block took more time than the products themselves (114 s a run, against
# 84 s)
KRYLOV_STATES = 5_000
MAX_KRYLOV = 100  # Krylov iterations at most before SUNDIALS shortens the step
# the Newton iteration's stop with a Krylov method: SUNDIALS' own (see NONLINEAR), as the
# Krylov method's tolerance follows it (NONLINEAR's tenth of it took 1.5 times the products at
# 1,000,000 states for a difference of 2e-7 of the temperatures)
KRYLOV_NONLINEAR = 0.1
# Newton steps on the tears at each stage of a fixed step, from the stage before
NEWTON_STEPS = 3


def segments(native: Native, spans: tuple, s, batch: int):
    """The integration over each span (t0, grid) in turn, each from where the one before
    ended (IDAS's own initial calculation at each start): (x0, z0, each span's parameters
    side by side) -> (x and z over every span's grid, side by side); mapped over `batch`
    members in threads (a member's spans one after the other in its thread). Made once a
    process for each run's spans and settings."""
    return native.made(("spans", spans, s.rtol, s.atol, s.step, batch),
                       lambda: members_of(_spans(native, spans, s), batch, True))


def _spans(native: Native, spans: tuple, s):
    integrators = [integrator(native, t0, grid, s) for t0, grid in spans]
    if len(spans) == 1:
        return integrators[0]
    ca = native.ca
    x = ca.MX.sym("x", integrators[0].size1_in(0))
    z = ca.MX.sym("z", integrators[0].size1_in(1))
    p = ca.MX.sym("p", integrators[0].size1_in(2), len(spans))
    xs, zs, at = [], [], (x, z)
    for k, G in enumerate(integrators):
        out = G(x0=at[0], z0=at[1], p=p[:, k])
        xs.append(out["xf"])
        zs.append(out["zf"])
        at = (out["xf"][:, -1], out["zf"][:, -1] if z.shape[0] else z)
    return ca.Function("spans", [x, z, p], [ca.horzcat(*xs), ca.horzcat(*zs)])


def scaled(native: Native, count: int, s, start=None, steps: int = MAX_STEPS):
    """The integration over (a, a + w) to `count` equal steps of the scaled time
    tau = (t - a)/w, a and w its last two parameters, at most `steps` steps to each:
    one integrator for every stretch of that many samples and every round of locating an
    event (a new one where the derivatives at the start are given)."""
    if start is not None:
        return _scaled(native, count, s, start, steps)
    return native.made(("scaled", count, s.rtol, s.atol, s.step, steps),
                       lambda: _scaled(native, count, s, None, steps))


def _scaled(native: Native, count: int, s, start, steps: int):
    ca, kind = native.ca, native.kind
    f = native.dae_function
    tau = kind.sym("tau")
    x = kind.sym("x", f.size1_in(1))
    z = kind.sym("z", f.size1_in(2))
    pp = kind.sym("p", f.size1_in(3))
    a, w = kind.sym("a"), kind.sym("w")
    ode, alg, _, _ = f(a + w * tau, x, z, pp, kind(0, 1))
    scaled = ca.Function("scaled", [tau, x, z, ca.vertcat(pp, a, w), kind(0, 1)],
                         [w * ode, alg, kind(0, 1), kind(0, 1)], ca.dyn_in(), ca.dyn_out())
    grid = list(np.arange(1, count + 1) / count)
    return integrator(native, 0.0, grid, s, scaled, start, steps)


def integrator(native: Native, t0: float, grid, s, dae=None, start=None,
               steps: int = MAX_STEPS) -> object:
    ca = native.ca
    # SUNDIALS' BDF holds its local error to the tolerances in its own norm; at half of
    # them its global error is about what LSODA's is at the tolerances themselves
    opts = {"abstol": s.atol / ACCURACY, "reltol": s.rtol / ACCURACY,
            "max_num_steps": steps,
            "disable_internal_warnings": True}  # a failure is ours to report, once
    if s.step is not None:
        opts["max_step_size"] = s.step
    krylov = native.dae["x"].shape[0] >= KRYLOV_STATES
    if krylov:
        # (CasADi makes a linear solver all the same: CSparse's is made in 4 s at 97,336
        # states, its default QR in 57 s)
        opts.update({"newton_scheme": "bcgstab", "use_preconditioner": False,
                     "max_krylov": MAX_KRYLOV, "linear_solver": "csparse"})
    if native.tear_names:
        # the error test on the states, as the Python backend's integrators do it (an
        # algebraic variable that starts moving fast would otherwise stall the first
        # step); the recorded tears are tested at each sample instead (and polished where
        # they fail), and they are consistent where a segment starts
        opts.update({"suppress_algebraic": True, "calc_ic": start is None})
        if start is not None:
            opts["init_xdot"] = list(start)
        return ca.integrator("segment", "idas", dae or native.dae_function, t0, list(grid),
                             opts)
    return ca.integrator("segment", "cvodes", dae or native.dae_function, t0, list(grid),
                         {**opts, "nonlin_conv_coeff": KRYLOV_NONLINEAR if krylov else NONLINEAR})


def stepper(native: Native, method: str):
    """One step of `euler` or `rk4` as the Python backend takes it, (a, dt, x, z, p) ->
    (x at a + dt, the tears of its last stage, how far the tears are from solved): at
    every stage the tears take NEWTON_STEPS steps of Newton's method with the block's
    Jacobian (equilibrated) from the stage before, a fixed number that a step this short
    needs (the last one's size, against SOLVED, says where it was not enough); the last
    stage at the left limit of a + dt (p's last entry). Made once a process."""
    return native.made(("step", method), lambda: _stepper(native, method))


def _stepper(native: Native, method: str):
    ca, kind = native.ca, native.kind
    d = native.dae
    n, m = d["x"].shape[0], d["z"].shape[0]
    a, dt = kind.sym("a"), kind.sym("dt")
    x, z, pp = kind.sym("x", n), kind.sym("z", m), kind.sym("p", d["p"].shape[0])
    ode = ca.Function("ode", [d["t"], d["x"], d["z"], d["p"]], [d["ode"]])
    off = []

    def derivative(t, xs, guess):
        tears = guess
        for _ in range(NEWTON_STEPS if m else 0):
            before, tears = tears, native.newton(t, xs, tears, pp)
        if m:
            off.append(ca.mmax(ca.fabs(tears - before) - SOLVED[0] * ca.fabs(tears)
                               - SOLVED[1]))
        return ode(t, xs, tears, pp), tears

    if method == "euler":
        k1, last = derivative(a, x, z)
        x_new = x + dt * k1
    else:
        k1, z1 = derivative(a, x, z)
        k2, z2 = derivative(a + dt / 2, x + dt / 2 * k1, z1)
        k3, z3 = derivative(a + dt / 2, x + dt / 2 * k2, z2)
        k4, last = derivative(a + dt, x + dt * k3, z3)
        x_new = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    worst = ca.mmax(ca.vertcat(*off)) if off else kind(-1)
    return ca.Function("step", [a, dt, x, z, pp], [x_new, last, worst], {"cse": True})


def steps(native: Native, method: str, batch: int, count: int):
    """`count` steps of each member in one call, a member's steps one after the other in
    its thread: (a, dt and the left limit of each step's end as rows of `count`, x, z, the
    parameters but that limit) -> (every step's x, z and how far its tears are from solved,
    side by side)."""
    return native.made(("steps", method, batch, count),
                       lambda: members_of(_steps(native, method, count), batch, True))


def _steps(native: Native, method: str, count: int):
    ca = native.ca
    step = stepper(native, method)
    a, dt, cap = (ca.MX.sym(name, 1, count) for name in ("a", "dt", "cap"))
    x, z = ca.MX.sym("x", step.size1_in(2)), ca.MX.sym("z", step.size1_in(3))
    p = ca.MX.sym("p", step.size1_in(4) - 1)
    xs, zs, off = step.mapaccum("steps", count, [2, 3], [0, 1])(
        a, dt, x, z, ca.vertcat(ca.repmat(p, 1, count), cap))
    return ca.Function("steps", [a, dt, cap, x, z, p], [xs, zs, off])


def partial_steps(native: Native, method: str, count: int):
    """`stepper` over `count` steps, each with its own start, length and parameters."""
    return native.made(("partial", method, count), lambda: stepper(native, method).map(count))
