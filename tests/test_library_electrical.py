"""The MSL's analog electrical components, power converters and DC machines of the standard
library (`electrical`, `powerconverters`, `machines`), each run on the native backend from its
spec in tests/specs/library/electrical/ and checked against its closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from conftest import ROOT, read_csv

SPECS = ROOT / "tests" / "specs" / "library" / "electrical"


@pytest.fixture
def run(cli, tmp_path):
    """run("name") -> {column: values} of tests/specs/library/electrical/name.spec, run on the
    native backend (which must not fall back)."""

    def go(name: str) -> dict[str, np.ndarray]:
        out = tmp_path / f"{name}.csv"
        r = cli("run", SPECS / f"{name}.spec", "--out", out)
        assert r.code == 0, r.err
        assert "on the Python backend" not in r.err, r.err
        assert "(native: " in r.out, r.out
        header, data = read_csv(out)
        return {column: data[:, k] for k, column in enumerate(header)}

    return go


def worst(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))


def mean(c, name, since):
    """The time average of `name` from `since` to the end (a run with `events = true`: each
    event a row before and one after, so the trapezoids follow the jumps)."""
    t = c["time"]
    w = t >= since
    return float(np.trapezoid(c[name][w], t[w]) / (t[w][-1] - t[w][0]))


def exlin(x, maxexp):
    """The MSL's exponential continued linearly above maxexp."""
    return np.where(x > maxexp, np.exp(maxexp) * (1 + x - maxexp), np.exp(np.minimum(x, maxexp)))


def test_sources_follow_their_formulas(run):
    c = run("sources")
    t = c["time"]
    on = lambda t0: t >= t0  # noqa: E731

    def phase(t0, period):
        """Time within the period and the period's count, from t0."""
        k = np.floor((t - t0) / period)
        return t - t0 - k * period, k

    def trapezoid(tau, amplitude, rising, width, falling):
        return np.where(tau < rising, amplitude * tau / rising, np.where(
            tau < rising + width, amplitude, np.where(
                tau < rising + width + falling,
                amplitude * (rising + width + falling - tau) / falling, 0)))

    w = 2 * np.pi
    expected = {
        # offset + V*cos(2 pi f (t - t0) + phase) from t0
        "cosV.v": 1 + np.where(on(0.1), 2 * np.cos(w * 3 * (t - 0.1) + 0.5), 0),
        # offset + V*exp(-damping (t - t0))*sin(2 pi f (t - t0) + phase) from t0
        "expSineV.v": -1 + np.where(on(0.2), 3 * np.exp(-2 * (t - 0.2))
                                    * np.sin(w * 2 * (t - 0.2) + 0.2), 0),
        "rampV.v": 2 * np.clip(t / 2, 0, 1),  # the MSL's default duration, 2 s
        # v = offset + V*sin(phi), der(phi) = 2 pi f: V = 2 + t, f = 1 + 2 t
        "sineVarV.v": 0.5 + (2 + t) * np.sin(w * (t + t ** 2)),
        "cosVarV.v": 2 * np.cos(w * 3 * t),  # the constant amplitude and frequency
        "r1.v": -1 + 3 * np.clip((t - 0.2) / 0.5, 0, 1),  # the current through 1 Ohm
        "r2.v": 0.5 + np.where(on(0.1), 2 * np.cos(w * 2 * (t - 0.1) - 0.3), 0),
        "r3.v": np.where(on(0.1), 2 * np.exp(-1.5 * (t - 0.1)) * np.sin(w * 3 * (t - 0.1)), 0),
        "r8.v": (1 + t) * np.sin(w * 2 * t),
        "r9.v": 3 * np.cos(w * (t + t ** 2 / 2)),
    }
    tau, k = phase(0.1, 0.6)  # two periods of the trapezoid, then the offset
    expected["trapV.v"] = 0.5 + np.where(on(0.1) & (k < 2), trapezoid(tau, 4, 0.1, 0.2, 0.15), 0)
    tau, k = phase(0.05, 0.3)
    expected["sawV.v"] = 1 + np.where(on(0.05), 2 * tau / 0.3, 0)
    # vMax*(1 - exp(-t/riseTimeConst)) during riseTime, then decaying with fallTimeConst
    top = 3 * (1 - np.exp(-0.4 / 0.1))
    expected["expV.v"] = 0.5 + np.where(t < 0.1, 0, np.where(
        t < 0.5, 3 * (1 - np.exp(-(t - 0.1) / 0.1)), top * np.exp(-(t - 0.5) / 0.2)))
    top = 2 * (1 - np.exp(-0.3 / 0.2))
    expected["r7.v"] = np.where(t < 0.05, 0, np.where(
        t < 0.35, 2 * (1 - np.exp(-(t - 0.05) / 0.2)), top * np.exp(-(t - 0.35) / 0.2)))
    tau, k = phase(0.1, 0.3)
    expected["r5.v"] = -0.5 + np.where(on(0.1), trapezoid(tau, 2, 0.05, 0.1, 0.05), 0)
    tau, k = phase(0.1, 0.4)
    expected["r6.v"] = np.where(on(0.1) & (k < 2), 3 * tau / 0.4, 0)
    integrated = {"sineVarV.v", "r9.v"}  # the phase is a state: the integrator's error
    for name, values in expected.items():
        assert worst(c[name], values) <= (5e-3 if name in integrated else 1e-9), name
    # the pulse: width 30 % of 0.25 s, three periods from 0.1 s (not at its corners)
    tau, k = phase(0.1, 0.25)
    away = (np.abs(tau) > 1e-6) & (np.abs(tau - 0.075) > 1e-6) & (np.abs(tau - 0.25) > 1e-6)
    pulse = 1 + np.where(on(0.1) & (k < 3) & (tau < 0.075), 2, 0)
    assert worst(c["r4.v"][away], pulse[away]) <= 1e-9
    assert c["r4.v"][-1] == 1  # after its third period


def test_diodes_conductor_and_a_heated_resistor(run):
    c = run("diodes")
    t = c["time"]
    v = -0.6 + 1.2 * t
    # the exponential diode: i = Ids*(exlin(v/Vt, Maxexp) - 1) + v/R
    i = 1e-6 * (exlin(v / 0.04, 15) - 1) + v / 1e8
    assert np.max(np.abs(c["diode.i"] - i) / (np.abs(i) + 1e-15)) <= 1e-9
    assert c["diode.i"][-1] > 1  # past Maxexp*Vt = 0.6 V: linear, no overflow
    # with its temperature dependency at the heat port's 350 K: Vt = N*k*T/q, the saturation
    # current scaled by (T/TNOM)^(XTI/N)*exp((T/TNOM - 1)*EG/(N*vt))
    k, q, T, N, TNOM = 1.380649e-23, 1.602176634e-19, 350, 1.5, 300.15
    vt = k * T / q
    hot = 1e-9 * (exlin(v / (N * vt), 15) - 1) * (T / TNOM) ** (3 / N) \
        * np.exp((T / TNOM - 1) * 1.11 / (N * vt)) + v / 1e8
    assert np.max(np.abs(c["hot.i"] - hot) / (np.abs(hot) + 1e-15)) <= 1e-9
    # the Zener diode through breakthrough (below -Bv), its ordinary range and forward
    vz, Vt, M, Bv, Ibv, Nbv, Ids, R = -6 + 7 * t, 0.04, 30, 5.1, 0.7, 0.74, 1e-6, 1e8
    zener = np.where(
        vz > M * Vt, Ids * (np.exp(M) * (1 + vz / Vt - M) - 1) + vz / R, np.where(
            vz + Bv < -M * Nbv * Vt,
            -Ids - Ibv * np.exp(M) * (1 - (vz + Bv) / (Nbv * Vt) - M) + vz / R,
            Ids * (np.exp(vz / Vt) - 1) - Ibv * np.exp(-(vz + Bv) / (Nbv * Vt)) + vz / R))
    assert np.max(np.abs(c["zener.i"] - zener) / (np.abs(zener) + 1e-12)) <= 1e-9
    assert c["zener.i"][0] < -1 and abs(c["zener.i"][len(t) // 2]) < 1e-5
    # a resistor at its port's 350 K: R*(1 + alpha*(T - T_ref)); its losses and the hot
    # diode's flow into the port
    Rh = 10 * (1 + 0.004 * 50)
    assert worst(c["heated.i"], 2 / Rh) <= 1e-12
    assert worst(c["heated.LossPower"], 4 / Rh) <= 1e-12
    assert worst(c["ambient.Q"], 4 / Rh + v * c["hot.i"]) <= 1e-9
    # a conductor at its fixed 320 K, G/(1 + alpha*(T - T_ref)), charging 1 F from 2 V
    G = 0.5 / (1 + 0.01 * 20)
    assert worst(c["conductor.i"], 2 * G * np.exp(-G * t)) <= 1e-5


def test_thyristors_and_a_diode_bridge_rectify(run):
    c = run("rectifiers")
    t = c["time"]
    source = 100 * np.sin(2 * np.pi * 50 * t)
    angle = (t * 50) % 1 * 360  # degrees of the line period
    # the thyristor fired at 60 degrees conducts until its current falls through zero at 180
    # (the leakage through Goff while blocking: 1e-5 S*100 V*10 Ohm)
    on = (angle > 60) & (angle < 180)
    away = np.abs(angle - 60) > 0.1
    assert worst(c["load1.v"][away], np.where(on, source, 0)[away]) <= 0.02
    assert np.mean(c["thyristor.off"] < 0.5) * 360 == pytest.approx(120, abs=1)
    # its mean load voltage, V/(2 pi)*(1 + cos(alpha))
    assert mean(c, "load1.v", 0) == pytest.approx(100 / (2 * np.pi) * 1.5, rel=1e-3)
    # the GTO conducts while fired, from 36 to 108 degrees, and turns off with its signal
    on = (angle > 36) & (angle < 108)
    away = (np.abs(angle - 36) > 0.1) & (np.abs(angle - 108) > 0.1)
    assert worst(c["load2.v"][away], np.where(on, source, 0)[away]) <= 0.02
    assert np.mean(c["gto.off"] < 0.5) * 360 == pytest.approx(72, abs=1)
    # the bridge: |vAC| on the DC side, mean 2*V/pi; the AC current that of 20 Ohm
    assert worst(c["bridge.vDC"], np.abs(source)) <= 1e-2
    assert worst(c["bridge.iAC"], source / 20) <= 1e-2
    assert mean(c, "bridge.vDC", 0) == pytest.approx(200 / np.pi, rel=1e-4)


def test_switches_commute_and_arcs_quench(run):
    c = run("switches")
    t = c["time"]
    before, after = t < 0.1, t > 0.1
    # the two-way switch moves 10 V from n1 (10 Ohm) to n2 (5 Ohm); the other the other way
    assert worst(c["r1.i"][before], 1) <= 1e-5 and worst(c["r2.i"][before], 0) <= 1e-3
    assert worst(c["r1.i"][after], 0) <= 1e-3 and worst(c["r2.i"][after], 2) <= 1e-5
    assert worst(c["r3.i"][after], 1) <= 1e-5 and worst(c["r4.i"][after], 0) <= 1e-3
    # closed, L*di/dt = 50 - i; from 0.5 s the arc: L*di/dt = 50 - i - min(60, 30 + 1e4*tau)
    i0 = 50 * (1 - math.exp(-5))
    tau = t - 0.5
    ramp = 1020 - 1e4 * tau + (i0 - 1020) * np.exp(-tau / 0.1)  # while the arc rises
    i1 = 1020 - 30 + (i0 - 1020) * math.exp(-0.03)
    flat = -10 + (i1 + 10) * np.exp(-(tau - 0.003) / 0.1)  # at Vmax = 60 V
    quench = 0.503 + 0.1 * math.log((i1 + 10) / 10)  # where flat reaches 0
    expected = np.where(t <= 0.5, 50 * (1 - np.exp(-10 * t)), np.where(
        tau < 0.003, ramp, np.where(t < quench, flat, 50 / (1 + 1e5))))
    assert worst(c["closer.i"], expected) <= 1e-3
    arcing = (t > 0.5) & (t < quench - 1e-3)
    assert worst(c["closer.v"][arcing], np.minimum(60, 30 + 1e4 * tau[arcing])) <= 1e-6
    assert c["closer.quenched"][t < 0.5].max() == 0 and c["closer.quenched"][-1] == 1
    assert c["closer.tSwitch"][-1] == pytest.approx(0.5, abs=1e-9)
    # the opener opened by `control = true` does the same
    assert worst(c["opener.i"], c["closer.i"]) <= 1e-6


def test_transformers_and_a_saturating_inductor(run):
    c = run("transformers")
    t = c["time"]
    L1, L2, M, R = 1, 0.25, 0.45, 1
    # secondary shorted through R: i2 = -(M/(L1*R))*(1 - exp(-t/tau)), tau = (L2 - M^2/L1)/R;
    # i1 = (t - M*i2)/L1 from v1 = L1*di1/dt + M*di2/dt = 1 V
    i2 = -(M / (L1 * R)) * (1 - np.exp(-t / ((L2 - M ** 2 / L1) / R)))
    assert worst(c["shorted.i2"], i2) <= 1e-8
    assert worst(c["shorted.i1"], (t - M * i2) / L1) <= 1e-8
    # the secondary open: the voltage ratio M/L1
    assert worst(c["open.v2"], M / L1 * c["open.v1"]) <= 1e-8
    # the ideal transformer: v2 = v1/n, into 2 Ohm, i1 = -i2/n
    v1 = 100 * np.sin(2 * np.pi * 50 * t)
    assert worst(c["ideal.v2"], v1 / 10) <= 1e-9
    assert worst(c["ideal.i2"], -v1 / 20) <= 1e-9
    assert worst(c["ideal.i1"], v1 / 200) <= 1e-9
    # with magnetization: v1 = Lm1*d(im1)/dt, im1 = i1 + i2/n
    im1 = 100 * (1 - np.cos(2 * np.pi * 50 * t)) / (2 * np.pi * 50 * 2)
    assert worst(c["magnetized.im1"], im1) <= 1e-5
    assert worst(c["magnetized.i1"], im1 + v1 / 200) <= 1e-5
    # the saturating inductor on 10 V: its flux Psi(i) = 10*t; Ipar from Lnom at Inom
    Lnom, Lzer, Linf, Inom = 1, 2, 0.5, 1
    Ipar = brentq(lambda x: x / Inom * (np.pi / 2 - np.arctan(x / Inom))
                  - (Lnom - Linf) / (Lzer - Linf), 1e-6, 10)
    assert c["saturating.Ipar"][0] == pytest.approx(Ipar, rel=1e-9)
    i = c["saturating.i"]
    assert worst(Linf * i + (Lzer - Linf) * Ipar * np.arctan(i / Ipar), 10 * t) <= 1e-6
    assert c["saturating.Lact"][0] == pytest.approx(Lzer)
    assert np.interp(Inom, i, c["saturating.Lact"]) == pytest.approx(Lnom, rel=1e-6)
    assert c["saturating.Lact"][-1] < Lnom


def test_op_amps_amplify_and_limit(run):
    c = run("opamps")
    t = c["time"]
    u, big = c["source.v"], c["big.v"]
    assert worst(c["ideal.v_out"], -10 * u) <= 1e-9  # inverting, -R2/R1
    assert worst(c["limited.v_out"], np.clip(11 * u, -5, 5)) <= 1e-4  # at VMax, VMin
    # inverting, -R6/R5 = -3, with the finite gain V0: v_out = -0.75*V0*big/(1 + 0.25*V0),
    # limited by the supply pins' +-12 V
    V0 = 15000
    vo = np.clip(-0.75 * V0 * big / (1 + 0.25 * V0), -12, 12)
    assert worst(c["supplied.v_out"], vo) <= 1e-4
    # the supply current, the power it takes over the 24 V between the supply pins
    vn = (big * 3000 + vo * 1000) / 4000
    i_out = -(vo / 500 + (vo - vn) / 3000)
    assert worst(c["supplied.i_s"], -vo * i_out / 24) <= 1e-6
    assert worst(c["vps.i"], -c["supplied.i_s"]) <= 1e-12
    assert worst(c["vns.i"], c["supplied.i_s"]) <= 1e-12
    # open loop with a first-order rise: V0*0.1 mV = 1.5 V with Tau = 1 ms from 0.1 s
    lag = np.where(t < 0.1, 0, 1.5 * (1 - np.exp(-(t - 0.1) / 1e-3)))
    assert worst(c["lag.v_out"], lag) <= 1e-5


def test_choppers_give_their_mean_output_voltages(run):
    c = run("choppers")
    since = 0.02  # 20 periods in: steady
    # step down: duty cycle 12 V/60 V = 0.2, mean output d*Vin, mean current d*Vin/R
    assert c["adaptor.dutyCycle"][-1] == pytest.approx(0.2)
    assert mean(c, "pwm1.fire", since) == pytest.approx(0.2, abs=1e-6)
    assert mean(c, "down.vDC2", since) == pytest.approx(12, rel=1e-4)
    assert mean(c, "l1.i", since) == pytest.approx(2.4, rel=1e-4)
    # step up: Vin/(1 - d) = 40 V
    assert mean(c, "c2.v", since) == pytest.approx(40, rel=5e-3)
    assert mean(c, "l2.i", since) == pytest.approx(40 ** 2 / 50 / 20, rel=1e-2)
    # H bridge: (2 d - 1)*Vin = 50 V into 10 Ohm
    assert mean(c, "bridge.vDC2", since) == pytest.approx(50, rel=1e-4)
    assert mean(c, "l3.i", since) == pytest.approx(5, rel=1e-3)
    # its losses leave through its heat port, and are the power it takes less what it gives
    assert worst(c["ambient.Q"], c["bridge.LossPower"]) <= 1e-9
    assert worst(c["bridge.powerDC1"] + c["bridge.powerDC2"], c["bridge.LossPower"]) <= 1e-6
    assert 0 < mean(c, "bridge.LossPower", since) < 1


def test_dc_machines_from_their_nominal_values(run):
    c = run("dcmachines")
    t = c["time"]
    wN = 1425 * 2 * np.pi / 60
    psi = (100 - 0.05 * 100) / wN  # (VaNominal - Ra*IaNominal)/wNominal
    free = np.argmin(np.abs(t - 0.75)) - 1  # before the load torque steps on
    # no-load speed Va/psi, with permanent magnets and with 1 A excitation alike
    assert c["pm.wMechanical"][free] == pytest.approx(100 / psi, rel=1e-5)
    assert c["ee.wMechanical"][free] == pytest.approx(100 / psi, rel=1e-5)
    # at the nominal torque psi*IaNominal: the nominal speed and current
    for m in ("pm", "ee"):
        assert c[f"{m}.wMechanical"][-1] == pytest.approx(wN, rel=1e-5), m
        assert c[f"{m}.ia"][-1] == pytest.approx(100, rel=1e-5), m
    # the excitation's time constant Le/Re whatever its stray part
    k = np.searchsorted(t, 0.01)
    assert c["ee.ie"][k] == pytest.approx(1 - math.exp(-t[k] * 100 / 1), rel=1e-5)
    # series excited at its nominal torque ViNominal*IaNominal/wNominal: its nominal speed
    wS = 1410 * 2 * np.pi / 60
    assert c["se.wMechanical"][-1] == pytest.approx(wS, rel=1e-3)
    assert c["se.ia"][-1] == pytest.approx(100, rel=1e-3)
    # locked, the windings at 353.15 K: Ra*(1 + alpha*(T - TaRef)); the stall torque
    # psi*Va/Ra and the losses Va^2/Ra into the heat port
    Ra, Re = 0.05 * (1 + 0.004 * 60), 0.01 * (1 + 0.004 * 60)
    assert c["pmLocked.ia"][-1] == pytest.approx(100 / Ra, rel=1e-6)
    assert c["pmLocked.tauElectrical"][-1] == pytest.approx(psi * 100 / Ra, rel=1e-6)
    assert c["pmLocked.Qa"][-1] == pytest.approx(-100 ** 2 / Ra, rel=1e-6)
    # the series machine's stall torque turnsRatio*Le*ia^2 = ViNominal/(wNominal*IaNominal)*ia^2
    ia = 100 / (Ra + Re)
    assert c["seLocked.ia"][-1] == pytest.approx(ia, rel=1e-6)
    assert c["seLocked.tauElectrical"][-1] == pytest.approx(94 / (wS * 100) * ia ** 2, rel=1e-6)
    assert c["seLocked.Qa"][-1] == pytest.approx(-ia ** 2 * Ra, rel=1e-6)
    assert c["seLocked.Qse"][-1] == pytest.approx(-ia ** 2 * Re, rel=1e-6)
    assert c["hot.Q"][-1] == pytest.approx(100 ** 2 / Ra + 100 ** 2 / (Ra + Re), rel=1e-6)


def test_the_old_names_are_aliases(cli, write, tmp_path):
    """IdealCommutingSwitch (MSL 3.2's IdealTwoWaySwitch), IdealOpAmp and LimitedOpAmp keep
    their old names and poles for one release; `import powerconverters;` brings its nested
    packages, a subpackage may be imported alone."""
    path = write("alias.spec", """
        import electrical;
        import powerconverters.DCDC;
        component Alias {
            electrical.IdealCommutingSwitch switch;
            electrical.IdealOpAmp amp;
            electrical.LimitedOpAmp limited;
            powerconverters.DCDC.Control.SignalPWM pwm(constantDutyCycle = 0.25);
            electrical.ConstantVoltage source(V = 1);
            electrical.Resistor r1;
            electrical.Resistor r2;
            electrical.Ground g;
            connect(source.p, switch.p, limited.p);
            connect(switch.n1, r1.p);
            connect(switch.n2, r2.p);
            connect(amp.out, amp.n);
            connect(g.p, source.n, r1.n, r2.n, amp.p, limited.n);
            switch.control = pwm.fire;
            simulate { stop = 0.004; output = 1e-5; events = true;
                       record = (r1.i, r2.i, amp.v_out, limited.v_out); }
        }
    """)
    out = tmp_path / "alias.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    assert "on the Python backend" not in r.err
    header, data = read_csv(out)
    c = {name: data[:, k] for k, name in enumerate(header)}
    assert mean(c, "r2.i", 0) == pytest.approx(0.25, rel=1e-3)  # p--n2 while fired
    assert mean(c, "r1.i", 0) == pytest.approx(0.75, rel=1e-3)
    assert worst(c["amp.v_out"], 0) <= 1e-12 and worst(c["limited.v_out"], 15) <= 1e-12
