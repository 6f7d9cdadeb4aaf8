"""The signal blocks of the standard library (api/library/blocks.spec), block by block, against
their formulas: each spec of tests/specs/library/blocks/ run through the command line on the
native backend (tests/agreement.py runs the same specs on every backend and compares them)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import ROOT, read_csv

SPECS = ROOT / "tests" / "specs" / "library" / "blocks"


@pytest.fixture
def run(cli, tmp_path):
    """run("name") -> {column: values} of tests/specs/library/blocks/name.spec, run natively."""

    def go(name: str, *extra) -> dict[str, np.ndarray]:
        out = tmp_path / f"{name}.csv"
        r = cli("run", SPECS / f"{name}.spec", "--out", out, *extra)
        assert r.code == 0, r.err
        assert "on the Python backend" not in r.err  # the native backend ran it
        header, data = read_csv(out)
        return {column: data[:, k] for k, column in enumerate(header)}

    return go


def close(a, b, tol):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) <= tol


def away(t, corners, gap=1e-6):
    """The samples not within `gap` of a corner (where a formula and a recorded jump may round
    to different sides)."""
    return np.all(np.abs(t[:, None] - np.asarray(corners)[None, :]) > gap, axis=1)


def amplitude(t, y, f, after):
    """The amplitude of the sine of frequency f in y after the transients: least squares on
    sin, cos and a constant."""
    k = t > after
    basis = np.c_[np.sin(2 * np.pi * f * t[k]), np.cos(2 * np.pi * f * t[k]), np.ones(k.sum())]
    (s, c, _), *_ = np.linalg.lstsq(basis, y[k], rcond=None)
    return math.hypot(s, c)


DB3 = 10 ** (-3 / 20)  # -3 dB: the Filter's normalization
HALF = 2 ** -0.5  # the Butterworth's and the MSL CriticalDamping's gain at the cut-off


# ---- Sources ----------------------------------------------------------------------------------

def test_sources_give_their_formulas(run):
    c = run("sources")
    t = c["time"]
    assert close(c["constant.y"], 2.5, 0)
    assert close(c["step.y"], np.where(t < 0.3, -1, 1), 0)  # offset, then offset + height
    assert close(c["ramp.y"], 1 + 3 * np.clip((t - 0.2) / 0.4, 0, 1), 1e-11)
    sine = 0.5 + np.where(t < 0.1, 0, 2 * np.sin(2 * np.pi * 1.5 * (t - 0.1) + 0.3))
    assert close(c["sine.y"], sine, 1e-11)
    # continuous: amplitude*sin(phase) before startTime
    sine = np.where(t < 0.25, np.sin(0.5), np.sin(2 * np.pi * (t - 0.25) + 0.5))
    assert close(c["sineC.y"], sine, 1e-11)
    cosine = 1 + np.where(t < 0.2, 0, 1.5 * np.cos(2 * np.pi * 2 * (t - 0.2) - 0.2))
    assert close(c["cosine.y"], cosine, 1e-11)
    expsine = np.where(t < 0.1, 0,
                       2 * np.exp(-1.5 * (t - 0.1)) * np.sin(2 * np.pi * 3 * (t - 0.1) + 0.1))
    assert close(c["expSine.y"], expsine, 1e-11)
    # 40 % of each 0.25 s period from 0.1 s, four periods
    k = away(t, np.r_[0.1 + 0.25 * np.arange(5), 0.2 + 0.25 * np.arange(4)])
    on = (t >= 0.1) & ((t - 0.1) % 0.25 < 0.1) & (t < 1.1)
    assert close(c["pulse.y"][k], 1 + 3 * on[k], 1e-12)
    k = away(t, 0.05 + 0.3 * np.arange(6))
    assert close(c["saw.y"][k], -1 + np.where(t < 0.05, 0, 2 * ((t - 0.05) % 0.3) / 0.3)[k], 1e-9)
    tau = (t - 0.1) % 0.6  # rising 0.1 s, width 0.2 s, falling 0.15 s in each 0.6 s, two periods
    shape = np.interp(tau, [0, 0.1, 0.3, 0.45, 0.6], [0, 1, 1, 0, 0])
    k = away(t, [0.1, 0.7, 1.3])
    assert close(c["trap.y"][k], 0.5 + 2 * np.where((t >= 0.1) & (t < 1.3), shape, 0)[k], 1e-9)
    # TimeTable: rows (0, 0), (0.5, 2), (0.5, 3), (1, 1) from startTime 0.2: a jump at 0.7 s, the
    # last segment's line (slope -4) after 1.2 s
    tau = t - 0.2
    table = np.where(tau < 0.5, 4 * tau, 3 - 4 * (tau - 0.5))
    k = away(t, [0.7])
    assert close(c["tt.y"][k], 1 + np.where(t < 0.2, 0, table)[k], 1e-9)
    # CombiTimeTable at (t - 0.1)/0.5, rows 0, 0.4, 0.4 (a jump), 1.2; LastTwoPoints outside
    tau = (t - 0.1) / 0.5
    y1 = np.where(tau < 0.4, 5 * tau, 3 - 2.5 * (tau - 0.4))
    y2 = np.where(tau < 0.4, 1, -1 + 1.25 * (tau - 0.4))
    k = away(t, [0.3])
    assert close(c["ct.y[1]"][k], 0.5 + y1[k], 1e-9)
    assert close(c["ct.y[2]"][k], y2[k], 1e-9)
    assert close(c["hold.y[1]"], np.interp(t, [0.2, 0.6, 1], [1, 3, 2]), 1e-9)  # HoldLastPoint
    k = away(t, [0.6, 1])
    assert close(c["stairs.y[1]"][k], np.select([t < 0.6, t < 1], [1, 3], 2)[k], 0)  # constant
    assert close(c["integ.y"], np.where(t < 0.3, -t, t - 0.6), 1e-9)  # the step integrated
    assert close(c["tMin"], 0, 0) and close(c["tMax"], 0.6, 1e-15)  # the rows' times, scaled
    # LimIntegrator, strict: up at 2/s to outMax = 1 at 0.5 s, from 0.8 s down to outMin = -0.5
    lim = np.where(t < 0.8, np.minimum(2 * t, 1), np.maximum(1 - 2 * (t - 0.8), -0.5))
    assert close(c["limStrict.y"], lim, 1e-4)  # no events: the limits within the steps


# ---- Continuous -------------------------------------------------------------------------------

def test_continuous_blocks_against_their_closed_forms(run):
    from scipy.linalg import expm

    c = run("continuous")
    t = c["time"]
    # LimIntegrator, k = 2: up at 2/s from 0 to outMax = 1 at t = 0.5, held; from t = 1 down at
    # 2/s to outMin = -0.5 at t = 1.75, held
    lim = np.where(t < 1, np.minimum(2 * t, 1), np.maximum(1 - 2 * (t - 1), -0.5))
    assert close(c["lim.y"], lim, 1e-6)
    assert t[np.argmax(c["lim.y"] >= 1 - 1e-9)] == pytest.approx(0.5, abs=1e-3)
    assert t[np.argmax(c["lim.y"] <= -0.5 + 1e-9)] == pytest.approx(1.75, abs=1e-3)
    # Derivative k*s/(1 + T*s) of 3*t: k*3*(1 - exp(-t/T))
    assert close(c["deriv.y"], 6 * (1 - np.exp(-t / 0.05)), 1e-5)
    # SecondOrder's step response, k = 1.5, w = 10, D = 0.3: the peak k*(1 + exp(-pi*D/sqrt(1 -
    # D^2))) at pi/wd
    k, w, D = 1.5, 10, 0.3
    wd = w * math.sqrt(1 - D ** 2)
    ratio = D / math.sqrt(1 - D ** 2)
    step = k * (1 - np.exp(-D * w * t) * (np.cos(wd * t) + ratio * np.sin(wd * t)))
    assert close(c["second.y"], step, 1e-5)
    peak = np.argmax(c["second.y"])
    assert c["second.y"][peak] == pytest.approx(k * (1 + math.exp(-math.pi * ratio)), rel=1e-5)
    assert t[peak] == pytest.approx(math.pi / wd, abs=1e-3)
    # StateSpace: x(t) = e^(A t) x0 + A^-1 (e^(A t) - I) B u for a constant u, y = C x + D u
    A = np.array([[0, 1], [-4, -0.4]])
    B = np.array([[0, 0], [1, 2]])
    C = np.array([[1, 0], [0, 1], [1, 1]])
    Dm = np.array([[0, 0], [0, 0], [0.5, 0]])
    u, x0 = np.array([1, -0.5]), np.array([0.2, 0])
    for n in range(0, len(t), 50):
        E = expm(A * t[n])
        x = E @ x0 + np.linalg.solve(A, (E - np.eye(2)) @ B @ u)
        assert [c["ss.x[1]"][n], c["ss.x[2]"][n]] == pytest.approx(x, abs=1e-6)
        assert [c[f"ss.y[{i}]"][n] for i in (1, 2, 3)] == pytest.approx(C @ x + Dm @ u, abs=1e-6)
    assert close(c["d.y"], 3 * np.cos(3 * t), 1e-6)  # der(sin(3 t))
    # Sum by its MSL size nin and by the old name n; LimPID's controlError and its old name err
    assert close(c["sumNew.y"], 14 * t, 1e-9) and close(c["sumOld.y"], 14 * t, 1e-9)
    assert close(c["pid.controlError"], c["pid.u_s"] - c["pid.u_m"], 1e-11)
    assert close(c["pid.err"], c["pid.controlError"], 0)


def test_filters_are_3_db_down_at_their_cut_off_and_pass_their_band(run):
    c = run("filters")
    t = c["time"]
    gain = lambda name, f, after=2: amplitude(t, c[f"{name}.y"], f, after)
    for n in (1, 2, 3):  # LowpassButterworth: |H(j w_c)| = 1/sqrt(2) for every order
        assert gain(f"bw{n}", 4) == pytest.approx(HALF, rel=1e-6), n
    assert c["bwDC.y"][-1] == pytest.approx(0.5, abs=1e-9)  # gain 1 at frequency 0
    # CriticalDamping, n = 3 sections at w = w_c/sqrt(2^(1/n) - 1): (1 + (2^(1/n) - 1))^(-n/2);
    # not normalized, each section's corner at f: (1/sqrt(2))^2
    assert gain("cd", 4) == pytest.approx(HALF, rel=1e-6)
    assert gain("cdRaw", 4) == pytest.approx(0.5, rel=1e-6)
    # high pass: -3 dB at f_cut, 1/sqrt(1 + (f_cut/f)^6) at 10 f_cut, nothing of a constant
    assert gain("hp", 4) == pytest.approx(HALF, rel=1e-6)
    assert gain("hpHF", 40) == pytest.approx(1 / math.sqrt(1 + 0.1 ** 6), rel=1e-6)
    assert close(c["hpDC.y"], 0, 1e-12)
    # band pass 2 .. 8 Hz: -3 dB at both edges, the gain at their geometric mean 4 Hz; the
    # critical damping's too (a narrower band, 3 .. 16/3 Hz: its poles stay complex), gain = 2
    assert gain("bpLow", 2, 3) == pytest.approx(HALF, rel=1e-6)
    assert gain("bpHigh", 8, 3) == pytest.approx(HALF, rel=1e-6)
    assert gain("bpMid", 4, 3) == pytest.approx(1, rel=1e-6)
    assert gain("bpCDLow", 3, 3) == pytest.approx(2 * DB3, rel=1e-6)
    assert gain("bpCDMid", 4, 3) == pytest.approx(2, rel=1e-6)
    # band stop 2 .. 8 Hz: -3 dB at the edges, 0 at the centre, 1 at frequency 0
    assert gain("bsLow", 2, 3) == pytest.approx(HALF, rel=1e-5)
    assert gain("bsMid", 4, 3) < 1e-5
    assert close(c["bsDC.y"], 0.5, 1e-9)
    assert gain("bsCheb", 8, 3) == pytest.approx(DB3, rel=1e-6)  # Chebyshev: -3 dB by design


# ---- Math -------------------------------------------------------------------------------------

def test_math_blocks_and_the_mean_over_a_period(run):
    c = run("math")
    t, s = c["time"], c["s"]
    assert close(s, np.sin(4 * np.pi * t), 1e-11)
    assert close(c["feedback.y"], 2 * t - s, 1e-11)
    assert close(c["add3.y"], 2 * t - s + 2, 1e-11)
    assert close(c["product.y"], t * s, 1e-11)
    assert close(c["division.y"], s / (1 + t), 1e-11)
    assert close(c["abs1.y"], np.abs(s), 1e-11) and close(c["absEvents.y"], np.abs(s), 1e-11)
    cos = c["c"]
    k = away(t, 0.125 + 0.25 * np.arange(8))  # the zeros of the cosine
    assert close(c["sign1.y"][k], np.sign(cos[k]), 0)
    assert close(c["signEvents.y"][k], np.sign(cos[k]), 0)
    assert close(c["sqrt1.y"], np.sqrt(1 + s), 1e-9)
    assert close(c["max1.y"], np.maximum(s, 0.5 - t), 1e-11)
    assert close(c["min1.y"], np.minimum(s, 0.5 - t), 1e-11)
    # Mean, f = 2 Hz: y0 over the first period, then each period's mean from its end on: of
    # 1 + 3 sin, 1; of |sin|, 2/pi; of -1 + sin, -1, clipped at 0
    first = t < 0.5 - 1e-9
    assert close(c["mean.y"][first], -1, 0) and close(c["mean.y"][~first], 1, 1e-6)
    assert close(c["meanAbs.y"][first], 0, 0) and close(c["meanAbs.y"][~first], 2 / np.pi, 1e-6)
    assert close(c["meanClipped.y"][first], 3, 0) and close(c["meanClipped.y"][~first], 0, 0)


# ---- Nonlinear --------------------------------------------------------------------------------

def test_variable_limiter_dead_zone_and_slew_rate_limiter(run):
    c = run("nonlinear")
    t, s = c["time"], c["s"]
    limited = np.clip(s, -0.3, 0.5 + 0.2 * t)  # between limit2 and limit1
    assert close(c["limiter.y"], limited, 1e-11) and close(c["strictLimiter.y"], limited, 1e-11)
    assert close(c["dead.y"], np.where(s > 0.4, s - 0.4, np.where(s < -0.4, s + 0.4, 0)), 1e-11)
    assert close(c["deadAsym.y"], np.where(s > 0.6, s - 0.6, np.where(s < -0.2, s + 0.2, 0)), 1e-11)
    # SlewRateLimiter, Td = 1e-3: starts at u = 0.3 (steady state); after the step to 1.3 at
    # 0.2 s it rises at Rising = 2/s until u - y = Rising*Td, then closes in as exp(-t/Td); the
    # same down to -0.2 from 1.2 s at Falling = -2/s
    R, Td = 2, 1e-3
    t1 = 0.2 + (1 - R * Td) / R
    t2 = 1.2 + (1.5 - R * Td) / R
    slew = np.select(
        [t < 0.2, t < t1, t < 1.2, t < t2],
        [0.3, 0.3 + R * (t - 0.2), 1.3 - R * Td * np.exp(-np.maximum(t - t1, 0) / Td),
         1.3 - R * (t - 1.2)],
        -0.2 + R * Td * np.exp(-np.maximum(t - t2, 0) / Td))
    assert close(c["slew.y"], slew, 1e-5)
    # from y_start = -1 (initType 4) at Rising = 3/s to 1.3, then down at Falling = -1/s
    R, Td = 3, 1e-4
    t1 = (2.3 - R * Td) / R
    rise = np.where(t < t1, -1 + R * t, 1.3 - R * Td * np.exp(-np.maximum(t - t1, 0) / Td))
    assert close(c["slewFrom.y"], np.where(t < 1.2, rise, 1.3 - (t - 1.2)), 1e-5)


# ---- Discrete ---------------------------------------------------------------------------------

def test_sampler_zero_order_hold_and_unit_delay_at_their_sample_instants(run):
    c = run("discrete")
    t = c["time"]
    u = lambda t: np.sin(2 * np.pi * t) + t
    assert close(c["u"], u(t), 1e-11)
    # each instant t0 + k*T samples u there (a row at an instant holds the value after it; rows
    # that round-off puts on either side of an instant are left out)
    n = away(t, np.r_[0.25 + 0.1 * np.arange(8), 0.1 * np.arange(11)], 1e-9)
    k = np.floor((t - 0.25) / 0.1 + 1e-9)
    assert close(c["sampler.y"][n], np.where(t < 0.25, 0, u(0.25 + 0.1 * k))[n], 1e-9)
    k = np.floor(t / 0.1 + 1e-9)
    assert close(c["hold.y"][n], u(0.1 * k)[n], 1e-9)
    assert close(c["delay.y"][n], np.where(k < 1, -1, u(0.1 * (k - 1)))[n], 1e-9)  # u(k - 1)
    # the staircase integrated: the whole steps before, and the current one so far
    whole = np.array([0.1 * sum(u(0.1 * j) for j in range(int(n))) for n in k])
    assert close(c["area.y"], whole + u(0.1 * k) * (t - 0.1 * k), 1e-8)


# ---- Logical ----------------------------------------------------------------------------------

def test_logical_blocks_hysteresis_timer_and_flip_flops(run):
    c = run("logical")  # events = true: a row just before and one just after each event
    t, s, cos = c["time"], c["s"], c["c"]
    # Hysteresis: on where sin rises above uHigh = 0.5, off where it falls below uLow = -0.3
    on, off = math.asin(0.5) / (2 * math.pi), 0.5 + math.asin(0.3) / (2 * math.pi)
    changes = np.nonzero(np.diff(c["hyst.y"]))[0]
    assert t[changes] == pytest.approx([on, off, 1 + on, 1 + off], abs=1e-9)
    for k in changes:
        assert s[k] == pytest.approx(0.5 if c["hyst.y"][k + 1] else -0.3, abs=1e-8)
    # Timer: the time since the hysteresis turned on, while it is on
    since = t - np.where(t < 1, on, 1 + on)
    assert close(c["timer.y"], np.where(c["hyst.y"] == 1, since, 0), 1e-9)
    # comparisons, away from their crossings
    for name, value, level in (("gt", s > 0.2, s - 0.2), ("lt", s < -0.1, s + 0.1),
                               ("greater", s > cos, s - cos), ("less", s < cos, s - cos)):
        k = np.abs(level) > 1e-6
        assert np.array_equal(c[f"{name}.y"][k], value[k]), name
    assert np.array_equal(c["and1.y"], c["gt.y"] * c["greater.y"])
    assert np.array_equal(c["or1.y"], np.maximum(c["lt.y"], c["less.y"]))
    assert np.array_equal(c["not1.y"], 1 - c["and1.y"])
    assert close(c["sw.y"], np.where(c["gt.y"] == 1, 1 + s, -2), 1e-11)
    # the switch's output integrated over two periods: 1 + sin where sin > 0.2, else -2
    a = math.asin(0.2) / (2 * math.pi)
    period = (0.5 - 2 * a) + math.cos(2 * math.pi * a) / math.pi - 2 * (0.5 + 2 * a)
    assert c["area.y"][-1] == pytest.approx(2 * period, rel=1e-6)
    # RSFlipFlop: set, hold, reset, hold, both (Q and QI false), set, hold, reset, hold
    edges = 0.1 * np.arange(1, 10)
    k = away(t, edges)
    window = np.searchsorted(edges, t[k], side="right")  # 0 before 0.1, 1 in [0.1, 0.2), ...
    Q = np.array([0, 1, 1, 0, 0, 0, 1, 1, 0, 0])[window]
    QI = np.array([1, 0, 0, 1, 1, 0, 0, 0, 1, 1])[window]
    assert np.array_equal(c["ff.Q"][k], Q) and np.array_equal(c["ff.QI"][k], QI)
    # Qini = true: Q from the start, until the reset at 0.3 s
    assert np.array_equal(c["ffSet.Q"][k], (t[k] < 0.3).astype(float))
    assert np.array_equal(c["ffSet.QI"][k], (t[k] >= 0.3).astype(float))


# ---- Tables -----------------------------------------------------------------------------------

def test_combi_table_1ds_interpolates_and_extrapolates_its_rows(run):
    c = run("tables")
    x = c["x"]
    assert close(x, c["time"] - 0.99975, 1e-9)
    rows = [0, 1, 1.5, 2.5]
    y1, y2 = [0, 2, 1, 3], [1, 1, 0, -1]
    # LastTwoPoints: the first segment's line below 0 (slopes 2 and 0), the last one's above
    # 2.5 (slopes 2 and -1)
    tab1 = np.where(x < 0, 2 * x, np.where(x > 2.5, 3 + 2 * (x - 2.5), np.interp(x, rows, y1)))
    tab2 = np.where(x < 0, 1, np.where(x > 2.5, -1 - (x - 2.5), np.interp(x, rows, y2)))
    assert close(c["tab.y[1]"], tab1, 1e-9) and close(c["tab.y[2]"], tab2, 1e-9)
    assert close(c["hold.y[1]"], np.interp(x, rows, y1), 1e-9)  # HoldLastPoint
    k = away(x, rows)
    stairs = np.array(y1)[np.maximum(np.searchsorted(rows, x[k], side="right") - 1, 0)]
    assert close(c["stairs.y[1]"][k], stairs, 0)  # ConstantSegments: each row up to the next
    assert close(c["line.y[1]"], 2 - 2 * (x - 1), 1e-9)  # two rows: their line everywhere
    assert close(c["uMax"], 2.5, 0)


def test_fixed_delay_holds_the_start_then_follows_its_input_a_delay_later(cli, tmp_path):
    """FixedDelay is `delay(u, delayTime)`: the Python backend keeps the run's past (the
    native one says it cannot). A sine delayed by 0.25 s, and der(x) = -x(t - 1) by the method
    of steps: x = 1 - t up to 1 s, then t^2/2 - 2t + 3/2."""
    out = tmp_path / "delay.csv"
    r = cli("run", SPECS / "delay.spec", "--out", out)
    assert r.code == 0, r.err
    assert "`delay` reads the run's past" in r.err
    header, data = read_csv(out)
    c = {column: data[:, k] for k, column in enumerate(header)}
    t = c["time"]
    late = np.where(t < 0.25, 0.0, np.sin(np.pi * (t - 0.25)))
    assert close(c["late.y"], late, 1e-6)
    steps = np.where(t <= 1, 1 - t, t * t / 2 - 2 * t + 1.5)
    assert close(c["x"], steps, 1e-6)
