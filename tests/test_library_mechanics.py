"""The standard library's mechanics, `translational` and `rotational`, with the MSL's names:
friction elements on the MSL's state machine (PartialFriction: `mode`, `startForward`,
`startBackward`, `locked`), hard stops, gears, sources and sensors, each run on the native
backend through the command line (the specs in tests/specs/library/mechanics/) and checked
against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import ROOT, read_csv

SPECS = ROOT / "tests" / "specs" / "library" / "mechanics"


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """results(name) -> {column: values} of the run of SPECS/name.spec, on the native backend."""
    from polesynth.cli import main
    import contextlib
    import io

    done: dict[str, dict[str, np.ndarray]] = {}
    folder = tmp_path_factory.mktemp("mechanics")

    def run(name: str) -> dict[str, np.ndarray]:
        if name not in done:
            out = folder / f"{name}.csv"
            err = io.StringIO()
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                code = main(["run", str(SPECS / f"{name}.spec"), "--out", str(out)])
            assert code == 0, err.getvalue()
            assert "on the Python backend" not in err.getvalue(), err.getvalue()
            header, data = read_csv(out)
            done[name] = {h: data[:, k] for k, h in enumerate(header)}
        return done[name]

    return run


def close(a, b, tol):
    return np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))) <= tol


def away(t, *events, margin=2e-3):
    """The samples farther than `margin` from every event time."""
    keep = np.ones(len(t), dtype=bool)
    for e in events:
        keep &= np.abs(t - e) > margin
    return keep


def bessel_step(t, t0, f_crit, af=1.3617, bf=0.6180):
    """The step response of Position's filter, s'' = (w^2/bf)*(1 - s) - (af*w/bf)*s' with
    w = 2*pi*f_crit, from rest at t0: an underdamped second-order lag (zeta < 1), and its slope."""
    w = 2 * math.pi * f_crit
    wn = w / math.sqrt(bf)
    zeta = af * w / bf / (2 * wn)
    wd = wn * math.sqrt(1 - zeta ** 2)
    tau = np.clip(t - t0, 0, None)
    decay = np.exp(-zeta * wn * tau)
    s = 1 - decay * (np.cos(wd * tau) + zeta * wn / wd * np.sin(wd * tau))
    v = decay * (wn ** 2 / wd) * np.sin(wd * tau)
    return np.where(t < t0, 0, s), np.where(t < t0, 0, v)


def first_order_step(t, t0, height, f_crit):
    """Speed's filter, a' = (v_ref - v)*w: v = height*(1 - exp(-w*tau)) and its integral."""
    w = 2 * math.pi * f_crit
    tau = np.clip(t - t0, 0, None)
    v = height * (1 - np.exp(-w * tau))
    s = height * (tau - (1 - np.exp(-w * tau)) / w)
    return s, v


def sign_regularized(x, x0):
    """SignForce/SignTorque's four regularizations of sign(x) below x0: Exp, Sine, Linear,
    CoSine, as the MSL writes them."""
    big = np.abs(x) >= x0
    return (2 / (1 + np.exp(np.clip(-x / (0.01 * x0), -700, 700))) - 1,
            np.where(big, np.sign(x), np.sin(np.pi / 2 * x / x0)),
            np.where(big, np.sign(x), x / x0),
            np.where(big, np.sign(x), np.sign(x) * (1 - np.cos(np.pi / 2 * x / x0))))


# ---- translational ----------------------------------------------------------------------------

def test_translational_sources_follow_their_formulas(results):
    c = results("translational_sources")
    t = c["time"]
    # Position(exact): s = s_ref = 0.5*sin(3t); the mass on it moves with it
    assert close(c["m1.s"], 0.5 * np.sin(3 * t), 1e-9)
    assert close(c["m1.v"], 1.5 * np.cos(3 * t), 1e-6)
    assert np.all(c["exact.v"] == 0)
    # Position(filtered, 5 Hz): the Bessel filter's step response to the step at 0.2 s
    s, v = bessel_step(t, 0.2, 5)
    assert close(c["m2.s"], s, 1e-5) and close(c["filtered.v"], v, 1e-3)
    # Speed(filtered, 20 Hz): the first-order lag of the step to 2 m/s at 0.2 s
    s, v = first_order_step(t, 0.2, 2, 20)
    assert close(c["m3.v"], v, 1e-5) and close(c["m3.s"], s, 1e-6)
    # Accelerate: a = 3t from rest
    assert close(c["acc.a"], 3 * t, 1e-9)
    assert close(c["m4.v"], 1.5 * t ** 2, 1e-5) and close(c["m4.s"], 0.5 * t ** 3, 1e-5)
    # ConstantForce 3 N on 2 kg; ForceStep 1 N, 5 N from 0.5 s, on 1 kg
    assert close(c["m5.s"], 0.75 * t ** 2, 1e-5)
    assert close(c["m6.v"], np.where(t < 0.5, t, 0.5 + 5 * (t - 0.5)), 1e-5)
    # Force2(f = -6) between masses of 1 and 3 kg: 6 N pushes them apart
    assert close(c["m7.s"], 3 * t ** 2, 1e-5) and close(c["m8.s"], -t ** 2, 1e-5)
    # Force(useSupport = false): 8 N on 4 kg, its reaction into the grounded support
    assert close(c["m9.s"], t ** 2, 1e-5)
    # ConstantSpeed: s = 0.7 t
    assert close(c["cspeed.v"], 0.7, 1e-12) and close(c["cspeed.s"], 0.7 * t, 1e-6)


def test_translational_speed_dependent_forces_and_sensors(results):
    c = results("translational_sources")
    t = c["time"]
    v = 2 * t - 1  # Speed(exact) with v_ref = 2t - 1
    assert close(c["drive.v"], v, 1e-9)
    assert close(c["linear.f"], -2 * np.abs(v / 0.5), 1e-8)  # -f_nominal*|v/v_nominal|
    assert close(c["linear2.f"], -2 * v / 0.5, 1e-8)  # ForceDirection = false
    assert close(c["quad.f"], -3 * (v / 2) ** 2, 1e-8)  # -f_nominal*(v/v_nominal)^2
    assert close(c["quad2.f"], -3 * v * np.abs(v) / 4, 1e-8)
    expected = sign_regularized(v, 0.1)
    for name, sgn in zip(("sgnExp", "sgnSine", "sgnLin", "sgnCos"), expected):
        assert close(c[f"{name}.f"], -sgn, 1e-8), name  # -f_nominal*sgn(v)
    # the sensors in the chain: the force into the loads, the speed, their product
    total = sum(c[f"{n}.f"] for n in ("linear", "linear2", "quad", "quad2", "sgnExp",
                                      "sgnSine", "sgnLin", "sgnCos"))
    assert close(c["multi.f"], total, 1e-8) and close(c["fsensor.f"], total, 1e-8)
    assert close(c["multi.v"], v, 1e-8)
    assert close(c["multi.power"], total * v, 1e-7) and close(c["power.power"], total * v, 1e-7)


def test_support_friction_sticks_below_its_break_away_force_and_slides_above(results):
    c = results("translational_friction")
    t = c["time"]
    # 7 N against f0_max = peak*f0 = 1.6*5 = 8 N: held, mode 0, locked, the friction force 7 N
    assert np.max(np.abs(c["m1.s"])) < 1e-12
    assert np.all(c["stuck.mode"] == 0) and np.all(c["stuck.locked"] == 1)
    assert close(c["stuck.f"], 7, 1e-9) and close(c["sensor1.f"], 7, 1e-9)
    # 10 N: it breaks away at once and slides against 5 N, a = (10 - 5)/2
    assert close(c["m2.v"], 2.5 * t, 1e-6)
    assert np.all(c["sliding.mode"][t > 0.001] == 1)
    assert close(c["sliding.f"], 5, 1e-9)
    # the table f(v) = 5 + 2v, extrapolated beyond its last row at 1 m/s: dv/dt = 15 - 2v
    assert close(c["m3.v"], 7.5 * (1 - np.exp(-2 * t)), 1e-4)  # rtol 1e-6 over the run
    assert close(c["table.f"], 5 + 2 * c["m3.v"], 1e-8)
    assert np.max(c["m3.v"]) > 6  # far beyond the table's last row


def test_brake_stops_a_sliding_mass_at_the_closed_form_time(results):
    c = results("translational_friction")
    t = c["time"]
    # mu*cgeo*fn = 0.5*1*10 = 5 N on 1 kg: from 3.07 m/s it stops at 3.07/5 s, then holds
    t_stop = 3.07 / 5
    keep = away(t, t_stop)
    assert close(c["speed1.v"][keep], np.maximum(3.07 - 5 * t, 0)[keep], 1e-6)
    assert np.all(c["brake1.mode"][keep] == np.where(t < t_stop, 1, 0)[keep])
    assert np.all(c["brake1.locked"][keep] == (t > t_stop)[keep])
    assert close(c["brake1.f"][keep], np.where(t < t_stop, 5, 0)[keep], 1e-9)
    # free (mode 2, no force) until its normal force comes at 0.2 s, then sliding backward
    # (mode -1) against -5 N until it stops at 0.2 + 1.93/5 s
    t_stop2 = 0.2 + 1.93 / 5
    keep = away(t, 0.2, t_stop2)
    v = np.where(t < 0.2, -1.93, np.minimum(-1.93 + 5 * (t - 0.2), 0))
    assert close(c["speed2.v"][keep], v[keep], 1e-6)
    mode = np.where(t < 0.2, 2, np.where(t < t_stop2, -1, 0))
    assert np.all(c["brake2.mode"][keep] == mode[keep])
    assert np.all(c["brake2.free"][keep] == (t < 0.2)[keep])
    assert close(c["brake2.f"][keep], np.where(t < 0.2, 0, np.where(t < t_stop2, -5, 0))[keep],
                 1e-9)
    # every mode is an exact whole number
    for name in ("stuck.mode", "sliding.mode", "brake1.mode", "brake2.mode"):
        assert np.all(c[name] == np.round(c[name])), name


def test_mass_with_stop_and_friction_stops_at_its_stops_and_holds(results):
    c = results("translational_stops")
    t = c["time"]
    # Coulomb 5 N against 20 N on 1 kg: a = 15 until its right end reaches smax: s = 1 - L/2
    hit = math.sqrt(2 * 0.9 / 15)
    keep = away(t, hit)
    before = t < hit
    assert close(c["stop.s"][keep], np.where(before, 7.5 * t ** 2, 0.9)[keep], 1e-6)
    assert close(c["stop.v"][keep], np.where(before, 15 * t, 0)[keep], 1e-6)
    assert np.all(c["stop.stopped"][keep] == np.where(before, 0, 1)[keep])
    assert np.all(c["stop.mode"][keep & (t > 0.001)] == np.where(before, 1, 0)[keep & (t > 0.001)])
    assert close(c["stop.f"][keep & ~before], 20, 1e-9)  # the stop holds the 20 N
    # thrown backward at 4 m/s, slowed by 5 N: s = -4t + 2.5t^2 reaches -0.9 at the root
    hit = (4 - math.sqrt(16 - 4 * 2.5 * 0.9)) / 5
    keep = away(t, hit)
    before = t < hit
    assert close(c["back.s"][keep], np.where(before, -4 * t + 2.5 * t ** 2, -0.9)[keep], 1e-6)
    assert close(c["back.v"][keep], np.where(before, -4 + 5 * t, 0)[keep], 1e-6)
    assert np.all(c["back.stopped"][keep] == np.where(before, 0, -1)[keep])
    assert np.all(c["back.mode"][keep] == np.where(before, -1, 0)[keep])
    # the MSL's defaults: held by 12 N < 1.001*(5 + 10); 20 N slides on the Stribeck curve
    assert np.max(np.abs(c["held.s"])) < 1e-12 and np.all(c["held.mode"] == 0)
    assert close(c["held.f"], 12, 1e-9)
    v, f = c["stribeck.v"], c["stribeck.f"]
    sliding = t > 0.001
    assert np.all(c["stribeck.mode"][sliding] == 1)
    # (within the integrator's rtol: IDAS interpolates the loop's unknowns apart from the states)
    assert close(f[sliding], v[sliding] + 5 + 10 * np.exp(-2 * v[sliding]), 1e-4)
    a = np.gradient(v, t)  # Newton's law: m*dv/dt = 20 - f
    assert close(a[5:-5], (20 - f)[5:-5], 2e-3)


def test_elasto_gap_pushes_and_never_pulls(results):
    c = results("translational_stops")
    t = c["time"]
    # undamped: contact from 0.1 s for half a period of sqrt(c/m) = 100 rad/s
    w, t_in = 100.0, 0.1
    t_out = t_in + math.pi / w
    keep = away(t, t_in, t_out, margin=1e-3)
    inside = (t > t_in) & (t < t_out)
    s = np.where(t < t_in, 0.1 - t, np.where(inside, -np.sin(w * (t - t_in)) / w, t - t_out))
    assert close(c["ball.s"][keep], s[keep], 1e-5)
    assert close(c["gap.f"][keep], np.where(inside, 1e4 * s, 0)[keep], 0.1)
    assert np.all(c["gap.contact"][keep] == inside[keep])
    assert c["ball.v"][-1] == pytest.approx(1, rel=1e-4)
    # the relative sensors read the ball against the wall
    assert close(c["relPos.s_rel"], c["ball.s"], 1e-12)
    assert close(c["relSpeed.v_rel"], c["ball.v"], 1e-8)
    # damped: the force is never a pull, and the ball leaves slower than it came
    assert np.all(c["dgap.f"] <= 1e-12)
    assert 0 < c["ball2.v"][-1] < 0.9


def test_rod_joins_two_masses_and_the_old_compliant_still_serves(results):
    c = results("translational_stops")
    t = c["time"]
    # 6 N on 1 + 2 kg: a = 2, the masses 0.5 m apart
    assert close(c["ma.s"], t ** 2, 1e-5) and close(c["mb.s"], 0.5 + t ** 2, 1e-5)
    assert close(c["acc.a"], 2, 1e-6) and close(c["speed.v"], 2 * t, 1e-6)
    assert close(c["rod.f_a"], 4, 1e-6)  # the rod carries what the 2 kg need
    # a spring on the alias `Compliant`: 100 N/m, 1 kg, from 0.1 m: 0.1*cos(10 t)
    assert close(c["bob.s"], 0.1 * np.cos(10 * t), 1e-5)


# ---- rotational -------------------------------------------------------------------------------

def test_rotational_brake_stops_an_inertia_and_heats_its_port(results):
    c = results("rotational_friction")
    t = c["time"]
    # tau = mu*cgeo*fn = 0.5*0.1*40 = 2 N*m on J = 0.5: stops at w0*J/(mu*cgeo*fn) = 2.5 s
    t_stop = 10 * 0.5 / 2
    keep = away(t, t_stop)
    w = np.maximum(10 - 4 * t, 0)
    assert close(c["speed.w"][keep], w[keep], 1e-6)
    assert np.all(c["brake.mode"][keep] == np.where(t < t_stop, 1, 0)[keep])
    assert close(c["brake.tau"][keep], np.where(t < t_stop, 2, 0)[keep], 1e-9)
    assert close(c["brake.lossPower"][keep], (2 * w * (t < t_stop))[keep], 1e-5)
    # its heat port: the kinetic energy J*(w0^2 - w^2)/2 into a capacitor of 10 J/K
    assert close(c["heat.T"], 300 + 0.25 * (100 - c["speed.w"] ** 2) / 10, 1e-6)
    # 2.5 N*m against 1.5*2 N*m at rest: held
    assert np.max(np.abs(c["held.phi"])) < 1e-12 and np.all(c["holding.mode"] == 0)
    assert close(c["holding.tau"], 2.5, 1e-9)


def test_clutch_couples_two_inertias_until_they_turn_together(results):
    c = results("rotational_friction")
    t = c["time"]
    # 3 N*m: J1 = 1 slows from 8 rad/s, J2 = 3 speeds up, equal at 2 s at (1*8)/(1 + 3)
    keep = away(t, 2)
    assert close(c["j1.w"][keep], np.where(t < 2, 8 - 3 * t, 2)[keep], 1e-6)
    assert close(c["j2.w"][keep], np.where(t < 2, t, 2)[keep], 1e-6)
    assert np.all(c["clutch.mode"][keep] == np.where(t < 2, -1, 0)[keep])  # w_rel < 0 sliding
    assert close(c["clutch.tau"][keep], np.where(t < 2, -3, 0)[keep], 1e-9)


def test_one_way_clutch_runs_free_until_the_driver_catches_up(results):
    c = results("rotational_friction")
    t = c["time"]
    # the driver, 2 N*m on 1 kg*m^2, reaches the load's 2 rad/s at 1 s; then both at 1 rad/s^2
    keep = away(t, 1)
    assert close(c["driver.w"][keep], np.where(t < 1, 2 * t, 1 + t)[keep], 1e-6)
    assert close(c["driven.w"][keep], np.where(t < 1, 2, 1 + t)[keep], 1e-6)
    assert np.all(c["freewheel.mode"][keep] == np.where(t < 1, 1, 0)[keep])
    assert np.all(c["freewheel.stuck"][keep] == (t > 1)[keep])
    assert close(c["freewheel.tau"][keep], np.where(t < 1, 0, -1)[keep], 1e-8)


def test_planetary_gear_rack_wheel_and_sensors(results):
    c = results("rotational_gears")
    t = c["time"]
    # (1 + ratio)*w_carrier = w_sun + ratio*w_ring with the sun at 3, the ring at 1 + 3t
    w_carrier = (3 + 2 * (1 + 3 * t)) / 3
    assert close(c["carrierSpeed.w"], w_carrier, 1e-6)
    assert close(c["slip.w_rel"], w_carrier - 3, 1e-6)
    assert close(c["twist.phi_rel"], (5 / 3 - 3) * t + t ** 2, 1e-6)
    # the carrier's 2 kg*m^2 at 2 rad/s^2 take 4 N*m: tau_carrier = -(1 + ratio)*tau_sun,
    # tau_ring = ratio*tau_sun
    assert close(c["planetary.tau_sun"], 4 / 3, 1e-5)
    assert close(c["planetary.tau_ring"], 8 / 3, 1e-5)
    # 3 N*m on the pinion (0.01) and, through 10 rad/m, 2 kg: 0.01 + 2/10^2 = 0.03 kg*m^2
    alpha = 3 / 0.03
    assert close(c["pinion.w"], alpha * t, 1e-4)
    assert close(c["carriage.v"], alpha * t / 10, 1e-5)
    assert close(c["carriage.s"], alpha * t ** 2 / 20, 1e-5)
    assert close(c["rack.f_flangeT"], -2 * alpha / 10, 1e-6)
    assert close(c["angle.phi"], alpha * t ** 2 / 2, 1e-4) and close(c["acc.a"], alpha, 1e-6)
    assert close(c["torqueSensor.tau"], 3, 1e-9) and close(c["multi.tau"], 3, 1e-9)
    assert close(c["multi.w"], alpha * t, 1e-4)
    assert close(c["powerSensor.power"], 3 * alpha * t, 1e-3)
    assert close(c["multi.power"], 3 * alpha * t, 1e-3)
    # a wheel of 0.3 m: 6 N*m are 20 N on 20 kg; its support takes the 6 N*m back
    assert close(c["cart.v"], t, 1e-6) and close(c["wheel.tau_supportR"], -6, 1e-9)
    # a torsion spring on the alias `Compliant`: 400 N*m/rad on 1 kg*m^2: 0.1*cos(20 t)
    assert close(c["bob.phi"], 0.1 * np.cos(20 * t), 1e-5)


def test_inertia_with_stop_and_friction_stops_at_its_stop(results):
    c = results("rotational_gears")
    t = c["time"]
    # 30 N*m against 15 N*m of Coulomb friction on 1 kg*m^2: phi = 7.5 t^2 up to phi_max = 1
    hit = math.sqrt(2 / 15)
    keep = away(t, hit)
    before = t < hit
    assert close(c["stop.phi"][keep], np.where(before, 7.5 * t ** 2, 1)[keep], 1e-6)
    assert close(c["stop.w"][keep], np.where(before, 15 * t, 0)[keep], 1e-6)
    assert np.all(c["stop.stopped"][keep] == np.where(before, 0, 1)[keep])
    late = keep & (t > 0.001)
    assert np.all(c["stop.mode"][late] == np.where(before, 1, 0)[late])
    assert close(c["stop.tau"][keep], np.where(before, 15, 30)[keep], 1e-9)


def test_rotational_sources_follow_their_formulas(results):
    c = results("rotational_sources")
    t = c["time"]
    assert close(c["i1.phi"], 0.5 * np.sin(3 * t), 1e-9) and np.all(c["exact.w"] == 0)
    phi, w = bessel_step(t, 0.2, 5)
    assert close(c["i2.phi"], phi, 1e-5) and close(c["filtered.w"], w, 1e-3)
    phi, w = first_order_step(t, 0.2, 2, 20)
    assert close(c["i3.w"], w, 1e-5) and close(c["i3.phi"], phi, 1e-6)
    assert close(c["acc.a"], 3 * t, 1e-9)
    assert close(c["i4.w"], 1.5 * t ** 2, 1e-5) and close(c["i4.phi"], 0.5 * t ** 3, 1e-5)
    assert close(c["cspeed.w"], 0.7, 1e-12) and close(c["cspeed.phi"], 0.7 * t, 1e-6)
    # Torque2(tau = -6) between 1 and 3 kg*m^2
    assert close(c["i5.phi"], 3 * t ** 2, 1e-5) and close(c["i6.phi"], -t ** 2, 1e-5)
    # TorqueStep (1, then 5 N*m from 0.5 s) on 2 kg*m^2 with its support on a housing of 6,
    # which the reaction turns the other way
    tau_int = np.where(t < 0.5, t, 0.5 + 5 * (t - 0.5))  # the integral of the torque
    assert close(c["i7.w"], tau_int / 2, 1e-5) and close(c["housing.w"], -tau_int / 6, 1e-5)
    # Torque(useSupport = false): 8 N*m on 4 kg*m^2
    assert close(c["i8.phi"], t ** 2, 1e-5)


def test_rotational_speed_dependent_and_eddy_current_torques(results):
    c = results("rotational_sources")
    t = c["time"]
    w = 2 * t - 1
    assert close(c["drive.w"], w, 1e-9)
    assert close(c["linear.tau"], 2 * np.abs(w / 0.5), 1e-8)  # tau_nominal*|w/w_nominal|
    assert close(c["linear2.tau"], 2 * w / 0.5, 1e-8)
    assert close(c["quad.tau"], 3 * (w / 2) ** 2, 1e-8)
    assert close(c["quad2.tau"], 3 * w * np.abs(w) / 4, 1e-8)
    for name, sgn in zip(("sgnExp", "sgnSine", "sgnLin", "sgnCos"), sign_regularized(w, 0.1)):
        assert close(c[f"{name}.tau"], sgn, 1e-8), name  # tau_nominal*sgn(w)
    assert close(c["constant.tau"], -1.5, 1e-12) and close(c["constant.w"], w, 1e-9)
    # eddy current: 2*tau_nominal*wn/(1 + wn^2), wn = w/(w_nominal*(1 + alpha20*(T - TRef)))
    wn = w / 0.4
    assert close(c["eddyCold.tau"], 2 * 5 * wn / (1 + wn ** 2), 1e-8)
    # useExcitationInput: the torque goes as the square of the excitation input
    assert close(c["eddyInput.tau"], 2 * 5 * (0.5 + t) ** 2 * wn / (1 + wn ** 2), 1e-8)
    T = c["eddy.TheatPort"]
    wn = w / (0.4 * (1 + 0.004 * (T - 300)))
    assert close(c["eddy.tau"], 2 * 5 * wn / (1 + wn ** 2), 1e-8)
    assert close(c["eddy.lossPower"], c["eddy.tau"] * w, 1e-8)
    # its losses heat the capacitor of 2 J/K on its port (a trapezoid of the recorded power)
    heat = 300 + np.concatenate([[0], np.cumsum(np.diff(t) * (
        c["eddy.lossPower"][1:] + c["eddy.lossPower"][:-1]) / 2)]) / 2
    assert close(c["heat.T"], heat, 2e-4) and close(T, c["heat.T"], 1e-12)
    assert c["heat.T"][-1] > 301
