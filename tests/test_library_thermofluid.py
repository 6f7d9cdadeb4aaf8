"""The thermo-fluid part of the standard library against closed forms and datasheet
definitions: `thermal` (Modelica.Thermal.HeatTransfer), `heatflow` (Modelica.Thermal.FluidHeatFlow)
and the datasheet components of `hydraulics`, each spec of tests/specs/library/thermofluid/ run
once through the command line on the native backend; and the two example circuits of
specs/examples/ that use them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import ROOT, read_csv

SPECS = ROOT / "tests" / "specs" / "library" / "thermofluid"
SIGMA = 5.670374419e-8  # the Stefan-Boltzmann constant, W/(m^2*K^4)
G_N = 9.80665  # the MSL's gravitation, m/s^2
WATER = dict(rho=995.6, cp=4177.0, cv=4177.0)  # the medium of the heatflow specs


@pytest.fixture(scope="module")
def runs():
    return {}


@pytest.fixture
def run(cli, tmp_path, runs):
    """run("name") -> {column: values} of tests/specs/library/thermofluid/name.spec, which must
    have run on the native backend."""

    def go(name: str, path=None) -> dict[str, np.ndarray]:
        if name not in runs:
            spec = path or SPECS / f"{name}.spec"
            out = tmp_path / f"{name}.csv"
            r = cli("run", spec, "--out", out)
            assert r.code == 0, r.err
            assert "on the Python backend" not in r.err, r.err
            assert "(native: " in r.out, r.out
            header, data = read_csv(out)
            runs[name] = {h: data[:, k] for k, h in enumerate(header)}
        return runs[name]

    return go


def close(a, b, tol):
    return np.max(np.abs(np.asarray(a, float) - np.asarray(b, float))) <= tol


def signed_root(dp, dp_tr):
    """hydraulics.signedRoot: the signed root, a cubic of equal value and slope below dp_tr."""
    dp = np.asarray(dp, float)
    return np.where(np.abs(dp) < dp_tr, dp / (4 * np.sqrt(dp_tr)) * (5 - (dp / dp_tr) ** 2),
                    np.sign(dp) * np.sqrt(np.abs(dp)))


def bisect(f, lo, hi, n=200):
    """The root of the increasing f between lo and hi (arrays of the same shape), elementwise."""
    lo, hi = np.array(lo, float), np.array(hi, float)
    for _ in range(n):
        mid = (lo + hi) / 2
        up = f(mid) > 0
        hi, lo = np.where(up, mid, hi), np.where(up, lo, mid)
    return (lo + hi) / 2


def expm(a):
    """exp(a) of a small square matrix: scaling and squaring of its Taylor series."""
    s = max(0, int(math.ceil(math.log2(max(np.abs(a).sum(axis=1).max(), 1e-300)))) + 1)
    b = a / 2 ** s
    result, term = np.eye(len(a)), np.eye(len(a))
    for k in range(1, 30):
        term = term @ b / k
        result = result + term
    for _ in range(s):
        result = result @ result
    return result


# ---- thermal ----------------------------------------------------------------------------------

def test_body_radiation_resistors_sensors_and_a_temperature_dependent_heat_flow(run):
    c = run("thermal_radiation")
    t = c["time"]
    # BodyRadiation: Q_flow = Gr*sigma*(T_a^4 - T_b^4), through the meter to the 300 K room
    q = 0.5 * SIGMA * (c["body.T"] ** 4 - 300.0 ** 4)
    assert close(c["radiation.Q_flow"], q, 1e-9 * np.max(q))
    assert close(c["meter.Q_flow"], q, 1e-9 * np.max(q))
    # C*dT/dt = -Gr*sigma*(T^4 - a^4) integrates to t = C/(Gr*sigma)*(F(T0) - F(T)),
    # F(T) = (ln((T - a)/(T + a)) - 2*atan(T/a))/(4*a^3)
    a = 300.0

    def F(T):
        return (np.log((T - a) / (T + a)) - 2 * np.arctan(T / a)) / (4 * a ** 3)

    assert close(1000 / (0.5 * SIGMA) * (F(500.0) - F(c["body.T"])), t, 5e-3)
    # two resistors in series between two capacities: T1 - T2 = 100*exp(-t/tau),
    # tau = (R1 + R2)*C1*C2/(C1 + C2) = 30 s; the relative sensor reads it
    dT = 100 * np.exp(-t / 30)
    assert close(c["difference.T_rel"], dT, 5e-3)  # the integration error of 400 K values
    assert close(c["difference.T_rel"], c["c1.T"] - c["c2.T"], 1e-9)
    assert close(c["r2.Q_flow"], (c["c1.T"] - c["c2.T"]) / 0.25, 1e-6)
    assert close(c["r1.dT"], 0.1 * c["r2.Q_flow"], 1e-9)
    assert close(200 * c["c1.T"] + 300 * c["c2.T"], 200 * 400 + 300 * 300, 1e-2)
    # FixedHeatFlow with alpha: C*dT/dt = Q*(1 + alpha*(T - T_ref)) gives
    # T = T_ref + (exp(alpha*Q*t/C) - 1)/alpha
    assert close(c["heated.T"], 300 + (np.exp(0.01 * 10 * t / 50) - 1) / 0.01, 1e-3)


def test_thermal_collector_and_prescribed_temperature(run):
    c = run("thermal_collector")
    t = c["time"]
    room = 300 + 2 * t
    flows = 0
    for name, C, T0 in (("b1", 10, 350), ("b2", 20, 320), ("b3", 40, 290)):
        # tau*dT/dt = T_room - T toward the ramp 300 + 2t:
        # T = 300 + 2(t - tau) + (T0 - 300 + 2 tau) e^(-t/tau)
        tau = 0.5 * C
        T = 300 + 2 * (t - tau) + (T0 - 300 + 2 * tau) * np.exp(-t / tau)
        assert close(c[f"{name}.T"], T, 5e-3), name  # the integration error of 400 K values
        flows = flows + (T - room) / 0.5
    assert close(c["collector.T_a2"], room, 1e-9)  # every port at port_b's temperature
    assert np.all(c["collector.Q_a4"] == 0)  # an unconnected port carries no heat
    assert close(c["meter.Q_flow"], flows, 2e-2)  # the sum of the collected heat flows
    assert close(c["room.Q"], c["meter.Q_flow"], 1e-9)  # what passes the meter enters the room


# ---- heatflow ---------------------------------------------------------------------------------

def test_heated_pipe_warms_its_medium_and_the_pump_overcomes_friction_and_height(run):
    c = run("heatflow_pipes")
    t = c["time"]
    rho, cp, cv = WATER["rho"], WATER["cp"], WATER["cv"]
    m_flow = rho * 1e-4
    assert close(c["flowMeter.y"], 1e-4, 1e-15)
    assert close(c["inlet.m_flow_port"], -m_flow, 1e-12)
    # m*cv*dT/dt = m_flow*cp*(T_in - T) + Q: T_in + Q/(m_flow*cp), reached with the time
    # constant tau = m*cv/(m_flow*cp)
    T_end = 293.15 + 2000 / (m_flow * cp)
    tau = 2 * cv / (m_flow * cp)
    T = T_end + (293.15 - T_end) * np.exp(-t / tau)
    assert close(c["pipe.T"], T, 1e-4)
    assert close(c["pump.T"], 293.15, 1e-9)  # the pump's medium is at the inlet's temperature
    assert close(c["pipe.T_q"], c["pipe.T"], 1e-9)  # tapT = 1: heat exchanged at the outlet
    assert close(c["thermometer.y"], c["pipe.T"], 1e-9)
    assert close(c["outlet.T_port"], c["pipe.T"], 1e-9)
    assert close(c["outlet.H_flow_port"], m_flow * cp * c["pipe.T"], 1e-6)  # the upstream enthalpy
    # SimpleFriction above V_flowLaminar: dpLaminar/V_flowLaminar*V + k*(V - V_flowLaminar)^2,
    # k = (dpNominal - dpLaminar/V_flowLaminar*V_flowNominal)/(V_flowNominal - V_flowLaminar)^2
    k = (1e4 - 100 / 1e-5 * 2e-4) / (2e-4 - 1e-5) ** 2
    friction = 100 / 1e-5 * 1e-4 + k * (1e-4 - 1e-5) ** 2
    assert close(c["pipe.pressureDrop"], friction, 1e-6)
    assert close(c["pipe.dp"], friction + rho * G_N * 0.5, 1e-6)  # and the height h_g
    assert close(c["manometer.y"], c["pipe.dp"], 1e-6)  # the outlet is at 0 Pa
    assert close(c["pump.dp"], -c["pipe.dp"], 1e-6)


def test_a_reversed_flow_carries_the_enthalpy_of_its_upstream_end(run):
    c = run("heatflow_pipes")
    t = c["time"]
    # V_flow = -2e-4 (b to a), the default medium: the pipe takes the 330 K of the ambient at
    # its b end, m*cv*dT/dt = |m_flow|*cp*(330 - T), tau = 1e-3/2e-4 = 5 s
    T = 330 + (293.15 - 330) * np.exp(-t / 5)
    assert close(c["pipe3.T"], T, 2e-3)
    assert close(c["pipe3.T_b"], 330, 1e-9)  # what flows in at b is the ambient's
    assert close(c["pipe3.T_a"], c["pipe3.T"], 1e-9)  # what leaves at a is the pipe's own
    assert close(c["pipe3.dT"], 330 - c["pipe3.T"], 1e-9)  # the MSL's T_b - T for V_flow < 0
    # tapT = 0.5: heat exchanged halfway between the inlet b and the outlet
    assert close(c["pipe3.heatPort_T"], (330 + c["pipe3.T"]) / 2, 1e-9)
    # the pump downstream follows the pipe's outlet with the same time constant
    Tp = 330 + (293.15 - 330) * (1 + t / 5) * np.exp(-t / 5)
    assert close(c["pump3.T"], Tp, 2e-3)
    assert close(c["sink3.T_port"], c["pump3.T"], 1e-9)
    assert close(c["source3.H_flow_port"], -2e-4 * 330, 1e-12)  # m_flow*h leaves the ambient


def test_closed_loop_stores_the_heat_it_is_given(run):
    c = run("heatflow_pipes")
    t = c["time"]
    # loop of pump2 -> heated2 -> isolated2 -> plain2 -> pump2, the default medium (all 1),
    # V_flow = 0.5: m_i*cv*dT_i/dt = m_flow*cp*(T_(i-1) - T_i) + Q_i, an affine system
    m = np.array([0.5, 2, 1.5, 1])
    q = np.array([0, 3.0, 0, 0])
    A = np.zeros((5, 5))
    for i in range(4):
        A[i, i] = -0.5 / m[i]
        A[i, (i - 1) % 4] = 0.5 / m[i]
        A[i, 4] = q[i] / m[i]
    x0 = np.array([300, 310, 290, 305, 1.0])
    T = np.array([expm(A * tk) @ x0 for tk in t])
    for k, name in enumerate(("pump2", "heated2", "isolated2", "plain2")):
        assert close(c[f"{name}.T"], T[:, k], 2e-3), name
    stored = sum(mk * c[f"{n}.T"] for mk, n in zip(m, ("pump2", "heated2", "isolated2", "plain2")))
    assert close(stored, m @ x0[:4] + 3 * t, 5e-3)  # cv = 1: the heat flow, all of it
    assert close(c["heated2.heatPort_T"], c["heated2.T"], 1e-9)
    assert np.all(c["plain2.heatPort_Q_flow"] == 0)
    # pressures around the loop: the isolated pipe's friction k = (20 - 10)/0.9^2, the default
    # pipes' 0.1/0.1*0.5 (k = 0); the pump makes up their sum, AbsolutePressure holds 1 bar
    assert close(c["isolated2.dp"], 1 / 0.1 * 0.5 + 10 / 0.81 * 0.4 ** 2, 1e-9)
    assert close(c["heated2.dp"], 0.5, 1e-12)
    assert close(c["pump2.dp"], -(c["isolated2.dp"] + c["heated2.dp"] + c["plain2.dp"]), 1e-9)
    assert close(c["pump2.p_a"], 1e5, 1e-9)
    assert close(c["level.m_flow_port"], 0, 1e-12)


def test_valves_linear_and_exponential_share_the_pumps_pressure_with_a_pipe(run):
    c = run("heatflow_valves")
    t = c["time"]
    rho = WATER["rho"]
    y = 0.2 + 0.08 * t
    kv_lin = 1e-3 * (0.01 + 0.99 * y)  # Kv1*(kv0 + (1 - kv0)*y/y1)
    kv_exp = 1e-3 * 0.05 * np.exp(np.log(1 / 0.05) * 0.5)  # Kv1*kv0*exp(log(1/kv0)*y/y1)
    assert close(c["linear.Kv"], kv_lin, 1e-12)
    assert close(c["exponential.Kv"], kv_exp, 1e-12)
    for name, kv in (("linear", kv_lin), ("exponential", kv_exp)):
        v = c[f"{name}.V_flow"] / kv  # dp = dp0*rho/rho0*(V_flow/Kv)*abs(V_flow/Kv)
        assert close(c[f"{name}.dp"], 1e5 * rho / 1000 * v * np.abs(v), 1e-6 * 5e4), name

    # the flow where the valves' drop and the pipe's add up to the pump's 0.5 bar
    k = (2e4 - 100 / 1e-5 * 1e-3) / (1e-3 - 1e-5) ** 2

    def pipe(V):
        return np.where(V > 1e-5, 1e7 * V + k * (V - 1e-5) ** 2, 1e7 * V)

    def flow(dp_valves):
        return (kv_lin + kv_exp) * np.sqrt(dp_valves * 1000 / (1e5 * rho))

    dp_valves = bisect(lambda d: d + pipe(flow(d)) - 5e4, np.zeros_like(t), np.full_like(t, 5e4))
    assert close(c["pipe.V_flow"], flow(dp_valves), 1e-9)
    assert close(c["linear.dp"], dp_valves, 1e-5 * 5e4)  # the loop's tears solved to rtol
    assert close(c["pump.V_flow"], c["linear.V_flow"] + c["exponential.V_flow"], 1e-12)
    assert close(c["pipe.dp"] + c["linear.dp"], 5e4, 1e-6)
    assert close(c["linear.T"], c["pump.T"], 1e-6)  # a valve holds no medium: it passes T on
    assert c["pump.T"][-1] == pytest.approx(300, abs=1e-3)  # warmed to the inlet's 300 K


# ---- hydraulics: datasheet components ---------------------------------------------------------

def test_orifice_passes_cd_a_root_of_its_drop_and_turns_laminar_near_zero(run):
    c = run("hydraulics_orifice_accumulator")
    t, p = c["time"], c["volume.p"]
    gain = 0.61 * 1e-7 * np.sqrt(2 / 853)
    # q = Cd*A*sqrt(2*dp/rho) above dp_tr, its cubic continuation below
    assert close(c["orifice.q"], gain * signed_root(p, 1e4), 1e-10 * gain * 3200)
    turbulent = p > 1e4
    assert close(c["orifice.q"][turbulent], 0.61 * 1e-7 * np.sqrt(2 * p[turbulent] / 853),
                 1e-10 * gain * 3200)
    # V/B*dp/dt = -q: sqrt(p) falls linearly at B*Cd*A*sqrt(2/rho)/(2V) while turbulent
    rate = 1.4e9 * gain / (2 * 1e-3)
    assert close(np.sqrt(p[turbulent]), np.sqrt(1e7) - rate * t[turbulent], 1e-2)
    # and near zero it decays exponentially at the laminar slope 5/4*Cd*A*sqrt(2/rho)/sqrt(dp_tr)
    late = (p < 50) & (p > 1e-3)
    slope = np.polyfit(t[late], np.log(p[late]), 1)[0]
    assert slope == pytest.approx(-1.4e9 / 1e-3 * 5 / 4 * gain / np.sqrt(1e4), rel=1e-3)


def test_accumulator_follows_its_polytropic_gas_law(run):
    c = run("hydraulics_orifice_accumulator")
    t = c["time"]
    # charged by 1e-4 m^3/s from 0 Pa: first its port's oil to the precharge, then the gas
    V = -1e-5 * 5e6 / 1.4e9 + 1e-4 * t
    assert close(c["accumulator.V"], V, 1e-12)
    gas = c["accumulator.V"] > 0
    law = (c["accumulator.p"] + 101325) * c["accumulator.V_gas"] ** 1.4  # p*V^n = const, absolute
    assert close(law[gas] / ((5e6 + 101325) * 1e-3 ** 1.4), 1, 1e-9)
    assert close(c["accumulator.p"][~gas], 5e6 + 1.4e9 * V[~gas] / 1e-5, 1)
    assert np.all(c["accumulator.p"][gas] >= 5e6 - 1e-3)
    # isothermal (n = 1) and charged to 8 MPa at the start, giving 5e-5 m^3/s
    law = (c["charged.p"] + 101325) * c["charged.V_gas"]
    assert close(law / ((4e6 + 101325) * 2e-3), 1, 1e-9)
    assert c["charged.p"][0] == pytest.approx(8e6, rel=1e-12)
    V0 = 2e-3 * (1 - (4e6 + 101325) / (8e6 + 101325))
    assert close(c["charged.V"], V0 - 5e-5 * t, 1e-12)


def test_relief_and_check_valves_open_at_their_cracking_pressure(run):
    c = run("hydraulics_relief_check")
    t = c["time"]
    stiffness = 1.4e9 / 1e-3  # B/V of each line
    for p_name, q_name, crack in (("line.p", "relief.q", 1e7), ("line2.p", "check.q", 5e4)):
        # the line fills at B/V*Q until the valve cracks at t_c, then settles at
        # p_crack + Q/dqdp with the time constant V/(B*dqdp)
        t_c = crack / (stiffness * 1e-4)
        p = np.where(t < t_c, stiffness * 1e-4 * t,
                     crack + 1e-4 / 1e-8 * (1 - np.exp(-np.maximum(t - t_c, 0) * stiffness * 1e-8)))
        assert close(c[p_name], p, 1e-5 * crack), p_name
        shut = c[p_name] < crack
        assert np.all(c[q_name][shut] == 0), q_name  # closed below its cracking pressure
        assert close(c[q_name][~shut], 1e-8 * (c[p_name][~shut] - crack), 1e-11), q_name
        assert c[q_name][-1] == pytest.approx(1e-4, rel=1e-6)  # at the end it takes the flow
    assert np.all(c["backflow.q"] == 0)  # a check valve blocks the other way


def test_pump_delivers_n_d_eta_v_and_the_motor_turns_at_the_speed_its_flow_gives(run):
    c = run("hydraulics_pump_motor")
    D, eta_v, eta_hm = 1e-5, 0.95, 0.9
    assert close(c["pump.n"], 25, 1e-9)
    assert close(c["pump.Q"], 25 * D * eta_v, 1e-15)  # Q = n*D*eta_v
    assert close(c["pump.q_b"], -25 * D * eta_v, 1e-15)
    tau = D * 1e7 / (2 * np.pi * eta_hm)  # the torque D*dp/(2*pi*eta_hm) it takes
    assert close(c["pump.tau"], tau, 1e-9)
    assert close(c["drive.tau_flange"], -tau, 1e-9)
    # the motor takes D*n/eta_v at every speed, and drives with eta_hm*D*dp/(2*pi)
    assert close(c["motor.q_a"], D * c["motor.n"] / eta_v, 1e-15)
    assert close(c["motor.tau_m"], eta_hm * D * c["motor.dp"] / (2 * np.pi), 1e-9)
    # settled: n = eta_v*Q/D, and the damper's d*w needs dp = 2*pi*d*w/(eta_hm*D)
    n = eta_v * 2e-4 / D
    w = 2 * np.pi * n
    assert c["motor.n"][-1] == pytest.approx(n, rel=1e-6)
    assert c["motor.dp"][-1] == pytest.approx(2 * np.pi * 0.05 * w / (eta_hm * D), rel=1e-5)
    assert c["inlet.p"][-1] == pytest.approx(c["motor.dp"][-1], rel=1e-12)


def test_proportional_valve_passes_its_nominal_flow_at_its_nominal_drop(run):
    c = run("hydraulics_directional_valves")
    t = c["time"]
    Q_nom = 6.667e-4
    # the spool: a second-order lag of f0 = 60 Hz, D = 0.8, from rest to the step u = 1
    w, D = 2 * np.pi * 60, 0.8
    wd = w * np.sqrt(1 - D ** 2)
    x = 1 - np.exp(-D * w * t) * (np.cos(wd * t) + D / np.sqrt(1 - D ** 2) * np.sin(wd * t))
    assert close(c["full.x"], x, 1e-5)
    # fully open, each edge at its nominal drop of 5 bar passes Q_nom; P-B stays shut
    for name in ("full.q_PA", "full.q_BT", "full.q_P"):
        assert c[name][-1] == pytest.approx(Q_nom, rel=1e-9), name
    assert np.all(c["full.q_PB"] == 0)
    opening = np.clip((np.minimum(c["full.x"], 1)), 0, 1)
    assert close(c["full.q_PA"], Q_nom * opening, 1e-9)  # in proportion to the opening
    # overlapped by 0.2 of the stroke and commanded to -0.6: the edges P-B and A-T open by
    # (0.6 - 0.2)/(1 - 0.2) = 0.5, none while the spool is within the overlap
    assert c["lapped.x"][-1] == pytest.approx(-0.6, rel=1e-6)
    for name in ("lapped.q_PB", "lapped.q_AT"):
        assert c[name][-1] == pytest.approx(0.5 * Q_nom, rel=1e-6), name
    inside = np.abs(c["lapped.x"]) <= 0.2
    assert inside.sum() > 10 and np.all(c["lapped.q_PB"][inside] == 0)
    assert np.all(c["lapped.q_PA"] == 0)
    # centred with A and B blocked: it leaks Q_leak from P to T at dp_leak (laminar), A and B
    # at half the supply
    assert c["centred.q_P"][-1] == pytest.approx(1.667e-6, rel=1e-6)
    assert c["centred.p_A"][-1] == pytest.approx(5e6, rel=1e-6)


def test_servovalve_passes_its_rated_flow_and_lags_90_degrees_at_f90(run):
    c = run("hydraulics_directional_valves")
    t = c["time"]
    # rated current, A joined to B: the rated drop over the two edges, 5 MPa each; with the
    # default leakage (1e-6 at dp_r) the valve passes Q_r + Q_leak
    assert c["rated.x"][-1] == pytest.approx(1, rel=1e-9)
    assert c["rated.q_P"][-1] == pytest.approx(6.333e-4 + 1e-6, rel=1e-6)
    assert c["rated.p_A"][-1] == pytest.approx(5e6, rel=1e-6)
    # a sine at f90: the steady response of w^2/(s^2 + 2*D*w*s + w^2) at s = j*w is -j/(2*D),
    # the amplitude 1/(2D) and the phase -90 deg
    settled = t > 0.04
    w = 2 * np.pi * 120
    expected = 0.5 / (2 * 0.7) * np.sin(w * t - np.pi / 2)
    assert close(c["swept.x"][settled], expected[settled], 1e-4)
    # centred, load ports blocked: the internal leakage at the supply of dp_r
    assert c["closed.q_P"][-1] == pytest.approx(1e-5, rel=1e-6)
    assert c["closed.p_A"][-1] == pytest.approx(5e6, rel=1e-6)


# ---- the example circuits ---------------------------------------------------------------------

def test_the_pump_charges_the_accumulator_until_the_relief_valve_cracks(run):
    c = run("pump_accumulator", ROOT / "specs" / "examples" / "pump_accumulator.spec")
    t = c["time"]
    Q = 0.95 * 4e-6 * 1450 / 60
    assert close(c["pump.Q"], Q, 1e-15)
    gas = c["accumulator.V"] > 1e-9
    law = (c["accumulator.p"][gas] + 101325) * (1e-3 - c["accumulator.V"][gas]) ** 1.4
    assert close(law / ((5e6 + 101325) * 1e-3 ** 1.4), 1, 1e-9)
    # charging: the pump's flow into the accumulator, until the relief valve cracks at 150 bar
    charging = (c["line.p"] < 1.5e7) & (t > 0.1)
    assert close(c["check.q"][charging], Q, 1e-2 * Q)  # less what the line's oil takes
    cracked = t[np.argmax(c["relief.q"] > 0)]
    V_full = 1e-3 * (1 - ((5e6 + 101325) / (1.5e7 - 5e4 + 101325)) ** (1 / 1.4))
    assert cracked == pytest.approx(V_full / Q, rel=2e-2)
    assert c["relief.q"][-1] == pytest.approx(Q, rel=1e-4)
    assert c["line.p"][-1] == pytest.approx(1.5e7 + Q / 1e-9, rel=1e-6)


def test_the_motors_speed_droops_when_the_load_comes_on(run):
    c = run("hydraulic_motor_speed", ROOT / "specs" / "examples" / "hydraulic_motor_speed.spec")
    t = c["time"]
    D, eta_v, eta_hm, d, ps = 1e-5, 0.95, 0.9, 0.01, 1.5e7
    G = 1e-6 / 1e7  # the valve's default leakage conductance of an edge

    def speed(load):
        # symmetric edges at the drop e each: p_A = ps - e, p_B = e, dp = ps - 2e across the
        # motor; the flow to the motor 0.5*Q_nom*sqrt(e/dp_nom) + G*e - G*(ps - e) = D*n/eta_v,
        # and its torque eta_hm*D*dp/(2*pi) = d*2*pi*n + load
        def residual(e):
            n = eta_v * (0.5 * 1.667e-4 * np.sqrt(e / 5e5) + G * e - G * (ps - e)) / D
            return eta_hm * D * (ps - 2 * e) / (2 * np.pi) - d * 2 * np.pi * n - load

        e = bisect(lambda e: -residual(e), np.array(1.0), np.array(ps / 2))
        return eta_v * (0.5 * 1.667e-4 * np.sqrt(e / 5e5) + G * e - G * (ps - e)) / D

    unloaded, loaded = speed(0.0), speed(10.0)
    assert c["motor.n"][np.searchsorted(t, 0.999)] == pytest.approx(unloaded, rel=1e-4)
    assert c["motor.n"][-1] == pytest.approx(loaded, rel=1e-4)
    assert loaded < 0.8 * unloaded


def test_heatflow_sources_take_their_inputs(run):
    # usePressureInput, useTemperatureInput, useVolumeFlowInput, usePressureIncreaseInput:
    # each option takes the constant's equation away and the input drives the source
    c = run("heatflow_inputs")
    t = c["time"]
    assert close(c["inlet.p_port"], 1e5 + 1e4 * t, 1e-9)
    assert close(c["inlet.T"], 300 + 10 * t, 1e-9)
    assert close(c["fan.V_flow"], 0.01 * (1 + t), 1e-12)
    assert close(c["pump.dp"], -500 * (1 + t), 1e-9)
    # the pipe laminar below 0.1 m^3/s: V_flow = dp*V_flowLaminar/dpLaminar
    assert close(c["pipe2.V_flow"], 500 * (1 + t) * 0.1 / 1e3, 1e-9)
