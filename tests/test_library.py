"""The model library (the standard library, api/library), component by component, against hand
calculations and closed forms, each run through the command line."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import LIBRARY, ROOT, read_csv

IMPORTS = "".join(f"import {name};\n" for name in (
    "electrical", "translational", "rotational", "thermal", "blocks", "machines", "hydraulics"))


@pytest.fixture
def simulate(cli, write, tmp_path):
    """simulate(body of a component named T) -> {name: column} of its run."""

    def run(body: str, *extra) -> dict[str, np.ndarray]:
        path = write("t.spec", IMPORTS + "component T {\n" + body + "\n}\n")
        out = tmp_path / "t.csv"
        r = cli("run", path, "--out", out, *extra)
        assert r.code == 0, r.err
        header, data = read_csv(out)
        return {name: data[:, k] for k, name in enumerate(header)}

    return run


def close(a, b, tol):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) <= tol


# ---- electrical -------------------------------------------------------------------------------

def test_rc_circuit_charges_with_its_time_constant(simulate):
    c = simulate("""
        electrical.StepVoltage source(V = 1, startTime = 0.5);
        electrical.Resistor r(R = 1000);
        electrical.Capacitor cap(C = 1e-3);
        electrical.Ground g;
        connect(source.p, r.p);
        connect(r.n, cap.p);
        connect(cap.n, source.n, g.p);
        init cap.v = 0;
        simulate { stop = 4; record = (cap.v, r.i); }""")
    t = c["time"]
    expected = np.where(t < 0.5, 0, 1 - np.exp(-(t - 0.5)))
    assert close(c["cap.v"], expected, 1e-5)
    assert close(c["r.i"], (np.where(t < 0.5, 0, 1) - c["cap.v"]) / 1000, 1e-8)


def test_rl_circuit_and_sensors(simulate):
    c = simulate("""
        electrical.ConstantVoltage source(V = 10);
        electrical.Resistor r(R = 2);
        electrical.Inductor l(L = 0.5);
        electrical.CurrentSensor ammeter;
        electrical.VoltageSensor voltmeter;
        electrical.Ground g;
        connect(source.p, ammeter.p);
        connect(ammeter.n, r.p);
        connect(r.n, l.p, voltmeter.p);
        connect(l.n, source.n, g.p, voltmeter.n);
        init l.i = 0;
        simulate { stop = 2; record = (ammeter.i, voltmeter.v); }""")
    t = c["time"]
    assert close(c["ammeter.i"], 5 * (1 - np.exp(-4 * t)), 1e-5)
    assert close(c["voltmeter.v"], 10 - 2 * c["ammeter.i"], 1e-8)


def test_signal_sources_give_their_waveforms(simulate):
    c = simulate("""
        electrical.RampVoltage ramp(V = 2, duration = 0.4, offset = 1, startTime = 0.2);
        electrical.PulseVoltage pulse(V = 3, width = 40, period = 0.25, startTime = 0.05);
        electrical.SineCurrent sine(I = 2, f = 2, phase = 0.5, startTime = 0.1);
        electrical.StepCurrent stepI(I = 4, offset = 1, startTime = 0.3);
        electrical.Resistor r1(R = 1);
        electrical.Resistor r2(R = 1);
        electrical.Resistor r3(R = 2);
        electrical.Resistor r4(R = 2);
        electrical.Ground g;
        connect(ramp.p, r1.p);
        connect(pulse.p, r2.p);
        connect(sine.n, r3.p);
        connect(stepI.n, r4.p);
        connect(ramp.n, pulse.n, sine.p, stepI.p, r1.n, r2.n, r3.n, r4.n, g.p);
        simulate { stop = 1; output = 0.001; record = (r1.v, r2.v, r3.v, r4.v); }""")
    t = c["time"]
    assert close(c["r1.v"], 1 + 2 * np.clip((t - 0.2) / 0.4, 0, 1), 1e-9)
    inside = (t >= 0.05) & (((t - 0.05) % 0.25) < 0.1)
    away = np.abs(((t - 0.05) % 0.25) - 0.1) > 1e-6  # not at a corner
    assert close(c["r2.v"][away], 3 * inside[away], 1e-9)
    sine = np.where(t < 0.1, 0, 2 * np.sin(2 * np.pi * 2 * (t - 0.1) + 0.5))
    assert close(c["r3.v"][t != 0.1], 2 * sine[t != 0.1], 1e-9)
    assert close(c["r4.v"][t != 0.3], 2 * np.where(t < 0.3, 1, 5)[t != 0.3], 1e-9)


def test_table_sources_interpolate_their_points(simulate):
    c = simulate("""
        electrical.TableVoltage tv(npoints = 3, times = [0.2, 0.5, 0.8], values = [1, 4, -2]);
        electrical.TableCurrent ti(times = [0, 1], values = [0, 2]);
        electrical.Resistor r1(R = 1);
        electrical.Resistor r2(R = 3);
        electrical.Ground g;
        connect(tv.p, r1.p);
        connect(ti.n, r2.p);
        connect(tv.n, ti.p, r1.n, r2.n, g.p);
        simulate { stop = 1; output = 0.01; record = (r1.v, r2.v); }""")
    t = c["time"]
    assert close(c["r1.v"], np.interp(t, [0.2, 0.5, 0.8], [1, 4, -2]), 1e-9)
    assert close(c["r2.v"], 3 * 2 * t, 1e-9)


def test_signal_sources_and_a_heating_resistor(simulate):
    """Signal-driven sources follow their input; a heating resistor's resistance follows its
    temperature, and its losses heat what its port is connected to."""
    c = simulate("""
        electrical.SignalVoltage sv;
        electrical.SignalCurrent sc;
        electrical.ConstantCurrent cc(I = 0.5);
        electrical.Resistor r1(R = 2);
        electrical.Resistor r2(R = 4);
        electrical.HeatingResistor heater(R_ref = 10, T_ref = 300, alpha = 0.004);
        thermal.FixedTemperature hot(T = 350);
        thermal.HeatCapacitor sink(C = 1e3);
        thermal.PrescribedHeatFlow cooling;
        electrical.Ground g;
        connect(sv.p, r1.p);
        connect(sc.n, r2.p);
        connect(cc.n, heater.p);
        connect(sv.n, sc.p, cc.p, r1.n, r2.n, heater.n, g.p);
        connect(heater.heatPort, hot.port);
        connect(cooling.port, sink.port);
        sv.v = 3*time;
        sc.i = 2*time;
        cooling.Q_flow = -10;
        init sink.T = 300;
        simulate { stop = 1; record = (r1.i, r2.v, heater.v, hot.Q, sink.T); }""")
    t = c["time"]
    assert close(c["r1.i"], 1.5 * t, 1e-9)
    assert close(c["r2.v"], 8 * t, 1e-9)
    R = 10 * (1 + 0.004 * 50)  # at the 350 K of its port
    assert close(c["heater.v"], 0.5 * R, 1e-9)
    assert close(c["hot.Q"], 0.5 ** 2 * R, 1e-9)  # its losses flow into the port held at 350 K
    assert close(c["sink.T"], 300 - 10 * t / 1e3, 1e-6)


def test_ideal_diode_rectifies_a_half_wave_at_events(cli, simulate):
    c = simulate("""
        electrical.SineVoltage source(V = 10, f = 50);
        electrical.IdealDiode d;
        electrical.Resistor load(R = 100);
        electrical.Ground g;
        connect(source.p, d.p);
        connect(d.n, load.p);
        connect(load.n, source.n, g.p);
        simulate { stop = 0.04; output = 1e-4; record = (load.v); }""")
    source = 10 * np.sin(2 * np.pi * 50 * c["time"])
    # conducting: the drop over Ron; blocking: the leakage through Goff
    assert close(c["load.v"], np.maximum(source, 0), 1e-3 * 10)
    assert np.all(c["load.v"] >= -1e-2)


def test_switches_open_and_close_on_their_control(simulate):
    c = simulate("""
        electrical.ConstantVoltage source(V = 10);
        electrical.IdealClosingSwitch closing;
        electrical.IdealOpeningSwitch opening;
        electrical.Resistor r1(R = 10);
        electrical.Resistor r2(R = 10);
        electrical.Ground g;
        connect(source.p, closing.p, opening.p);
        connect(closing.n, r1.p);
        connect(opening.n, r2.p);
        connect(r1.n, r2.n, source.n, g.p);
        closing.control = time >= 0.5;
        opening.control = time >= 0.5;
        simulate { stop = 1; output = 0.01; record = (r1.i, r2.i); }""")
    before, after = c["time"] < 0.5, c["time"] > 0.5
    assert close(c["r1.i"][before], 0, 1e-3) and close(c["r1.i"][after], 1, 1e-5)
    assert close(c["r2.i"][before], 1, 1e-5) and close(c["r2.i"][after], 0, 1e-3)


def test_op_amps_amplify_and_saturate(simulate):
    c = simulate("""
        electrical.SineVoltage source(V = 1, f = 1);
        electrical.Resistor r1(R = 1000);
        electrical.Resistor r2(R = 10000);
        electrical.IdealOpAmp amp;
        electrical.LimitedOpAmp limited(V0 = 1e5, Vps = 5, Vns = -5);
        electrical.Resistor r3(R = 1000);
        electrical.Resistor r4(R = 10000);
        electrical.Ground g;
        connect(source.p, r1.p, limited.p);
        connect(r1.n, r2.p, amp.n);
        connect(r2.n, amp.out);
        connect(limited.out, r4.p);
        connect(r4.n, r3.p, limited.n);
        connect(amp.p, source.n, r3.n, g.p);
        simulate { stop = 1; output = 0.01; record = (source.v, amp.v_out, limited.v_out); }""")
    v = c["source.v"]
    assert close(c["amp.v_out"], -10 * v, 1e-9)
    # non-inverting: gain 1 + r4/r3 = 11, clipped at the supplies
    assert close(c["limited.v_out"], np.clip(11 * v, -5, 5), 1e-3)


# ---- translational ----------------------------------------------------------------------------

def test_mass_on_a_spring_oscillates_with_its_period(simulate):
    c = simulate("""
        translational.Fixed fixed;
        translational.Spring spring(c = 100);
        translational.Mass mass(m = 1);
        connect(fixed.flange, spring.flange_a);
        connect(spring.flange_b, mass.flange_a);
        init mass.s = 0.1;
        init mass.v = 0;
        simulate { stop = 2; output = 0.001; record = (mass.s, mass.v); }""")
    t = c["time"]
    # three undamped periods at rtol 1e-6: the phase error of a BDF method grows with them
    assert close(c["mass.s"], 0.1 * np.cos(10 * t), 5e-6)
    assert close(c["mass.v"], -np.sin(10 * t), 5e-5)


def test_force_with_support_and_position_sensor(simulate):
    """A force between a mass and a support that is itself a free mass: action and reaction,
    the centre of mass at rest."""
    c = simulate("""
        translational.Force f;
        translational.Mass a(m = 2);
        translational.Mass b(m = 6);
        translational.PositionSensor where;
        connect(f.flange, a.flange_a, where.flange);
        connect(f.support, b.flange_a);
        f.f = 12;
        init a.s = 0;
        init a.v = 0;
        init b.s = 0;
        init b.v = 0;
        simulate { stop = 1; record = (where.s, b.s); }""")
    t = c["time"]
    assert close(c["where.s"], 12 / 2 * t ** 2 / 2, 1e-6)
    assert close(c["b.s"], -12 / 6 * t ** 2 / 2, 1e-6)


def test_damper_and_spring_damper(simulate):
    c = simulate("""
        translational.Fixed fixed;
        translational.Damper damper(d = 2);
        translational.Mass mass(m = 1);
        connect(fixed.flange, damper.flange_a);
        connect(damper.flange_b, mass.flange_a);
        init mass.v = 1;
        translational.Fixed fixed2;
        translational.SpringDamper sd(c = 400, d = 10, s_rel0 = 0.5);
        translational.Mass mass2(m = 1);
        translational.ForceFixed push;
        connect(fixed2.flange, sd.flange_a);
        connect(sd.flange_b, mass2.flange_a);
        connect(mass2.flange_b, push.flange);
        push.f = 20;
        init mass2.s = 0.5;
        init mass2.v = 0;
        simulate { stop = 3; output = 0.001; record = (mass.v, mass.s, mass2.s); }""")
    t = c["time"]
    assert close(c["mass.v"], np.exp(-2 * t), 1e-6)
    assert close(c["mass.s"], (1 - np.exp(-2 * t)) / 2, 1e-6)
    assert abs(c["mass2.s"][-1] - (0.5 + 20 / 400)) < 1e-5  # at rest: the spring takes the force


def test_elasto_backlash_carries_no_force_inside_its_play(simulate):
    c = simulate("""
        translational.Fixed fixed;
        translational.ElastoBacklash gap(c = 1e4, d = 10, b = 0.02);
        translational.Mass mass(m = 1);
        connect(fixed.flange, gap.flange_a);
        connect(gap.flange_b, mass.flange_a);
        init mass.s = 0;
        init mass.v = 0.1;
        simulate { stop = 1; output = 0.0005; record = (mass.s, gap.f); }""")
    inside = np.abs(c["mass.s"]) < 0.01 - 1e-9
    assert np.all(c["gap.f"][inside] == 0)
    assert np.any(~inside)  # it reached the end of the play and came back
    assert np.all(np.abs(c["mass.s"]) < 0.02)


def test_mass_with_stops_rests_on_its_stop_or_bounces(simulate):
    body = """
        translational.MassWithStops mass(m = 1, smin = -1, smax = 0.5, restitution = {e});
        translational.ForceFixed push;
        connect(mass.flange, push.flange);
        push.f = (if time < 2 then 1 else -1);
        init mass.s = 0;
        init mass.v = 0;
        simulate {{ stop = 2.5; output = 0.001; record = (mass.s, mass.v); }}"""
    c = simulate(body.format(e=0))
    t = c["time"]
    hit = math.sqrt(2 * 0.5)  # under a force of 1 N, the stop 0.5 m away is reached at t = 1 s
    resting = (t > hit + 1e-3) & (t < 2)
    assert close(c["mass.s"][resting], 0.5, 1e-6) and close(c["mass.v"][resting], 0, 1e-9)
    assert c["mass.s"][-1] < 0.5 - 0.1  # released when the force turns
    c = simulate(body.format(e=0.5))
    after = np.argmax(t > hit + 1e-3)
    assert c["mass.v"][after] == pytest.approx(-0.5 * hit + (t[after] - hit), abs=2e-3)


def test_friction_sticks_below_the_break_away_force_and_slides_above(simulate):
    body = """
        translational.Mass mass(m = 2);
        translational.Friction friction(F_coulomb = 5, F_stiction = 8);
        translational.ForceFixed push;
        connect(push.flange, mass.flange_a);
        connect(mass.flange_b, friction.flange);
        push.f = {force};
        init mass.s = 0;
        init mass.v = 0;
        simulate {{ stop = 1; output = 0.001; record = (mass.s, mass.v); }}"""
    stuck = simulate(body.format(force=7))
    assert np.max(np.abs(stuck["mass.s"])) < 1e-5
    sliding = simulate(body.format(force=10))
    t = sliding["time"]
    late = t > 0.1  # after breaking away it slides with (10 - 5)/2 m/s^2
    slope = np.polyfit(t[late], sliding["mass.v"][late], 1)[0]
    assert slope == pytest.approx(2.5, rel=1e-3)
    # pushed and then let go: it slows under the Coulomb force and sticks where it stops
    c = simulate(body.format(force="(if time < 0.3 then 10 else 0)"))
    v_end = np.interp(0.3, c["time"], c["mass.v"])
    stop = 0.3 + v_end / 2.5
    after = c["time"] > stop + 0.01
    assert close(c["mass.v"][after], 0, 1e-4)
    assert np.ptp(c["mass.s"][after]) < 1e-5


# ---- rotational -------------------------------------------------------------------------------

def test_torque_through_an_ideal_gear_accelerates_the_reflected_inertia(simulate):
    c = simulate("""
        rotational.Fixed fixed;
        rotational.TorqueStep drive(stepTorque = 3, startTime = 0);
        rotational.Inertia motor(J = 0.5);
        rotational.IdealGear gear(ratio = 4);
        rotational.Inertia load(J = 8);
        rotational.SpeedSensor speed;
        connect(drive.flange, motor.flange_a);
        connect(motor.flange_b, gear.flange_a);
        connect(gear.flange_b, load.flange_a, speed.flange);
        connect(gear.support, fixed.flange);
        init motor.w = 0;
        init motor.phi = 0;
        simulate { stop = 1; record = (motor.w, speed.w); }""")
    a = 3 / (0.5 + 8 / 4 ** 2)  # the load's inertia reflected through the ratio squared
    assert close(c["motor.w"], a * c["time"], 1e-6)
    assert close(c["speed.w"], a * c["time"] / 4, 1e-6)


def test_bearing_friction_holds_below_its_break_away_torque(simulate):
    body = """
        rotational.Inertia disk(J = 0.5);
        rotational.BearingFriction bearing(tau_coulomb = 2, tau_stiction = 3);
        rotational.TorqueStep drive(stepTorque = {torque});
        connect(drive.flange, disk.flange_a);
        connect(disk.flange_b, bearing.flange);
        init disk.phi = 0;
        init disk.w = 0;
        simulate {{ stop = 1; output = 0.001; record = (disk.phi, disk.w); }}"""
    held = simulate(body.format(torque=2.5))
    assert np.max(np.abs(held["disk.phi"])) < 1e-4
    turning = simulate(body.format(torque=4))
    late = turning["time"] > 0.1
    slope = np.polyfit(turning["time"][late], turning["disk.w"][late], 1)[0]
    assert slope == pytest.approx((4 - 2) / 0.5, rel=1e-3)


def test_rotational_spring_damper_settles_at_the_static_twist(simulate):
    c = simulate("""
        rotational.Fixed fixed;
        rotational.SpringDamper shaft(c = 100, d = 5);
        rotational.Inertia disk(J = 0.1);
        rotational.TorqueStep torque(stepTorque = 2);
        connect(fixed.flange, shaft.flange_a);
        connect(shaft.flange_b, disk.flange_a);
        connect(disk.flange_b, torque.flange);
        init disk.phi = 0;
        init disk.w = 0;
        simulate { stop = 2; record = (shaft.phi_rel, shaft.tau); }""")
    assert c["shaft.phi_rel"][-1] == pytest.approx(2 / 100, rel=1e-5)
    assert c["shaft.tau"][-1] == pytest.approx(2, rel=1e-5)


def test_rotational_elasto_backlash_turns_freely_through_its_play(simulate):
    c = simulate("""
        rotational.Fixed fixed;
        rotational.ElastoBacklash play(c = 1e3, b = 0.1);
        rotational.Inertia disk(J = 0.01);
        connect(fixed.flange, play.flange_a);
        connect(play.flange_b, disk.flange_a);
        init disk.phi = 0;
        init disk.w = 1;
        simulate { stop = 0.3; output = 0.0005; record = (disk.phi, disk.w, play.tau); }""")
    free = c["time"] < 0.05 - 1e-6  # the play's end, 0.05 rad away at 1 rad/s
    assert close(c["disk.phi"][free], c["time"][free], 1e-6)
    assert np.all(c["play.tau"][free] == 0)
    # on contact an undamped spring throws it back at the speed it came with
    assert np.min(c["disk.w"]) == pytest.approx(-1, rel=1e-3)


# ---- thermal ----------------------------------------------------------------------------------

def test_heat_capacitor_cools_through_a_conductor_and_heats_by_convection(simulate):
    c = simulate("""
        thermal.HeatCapacitor body(C = 100);
        thermal.ThermalConductor wall(G = 5);
        thermal.FixedTemperature ambient(T = 300);
        connect(body.port, wall.port_a);
        connect(wall.port_b, ambient.port);
        init body.T = 350;
        thermal.HeatCapacitor heated(C = 10);
        thermal.FixedHeatFlow heater(Q_flow = 20);
        thermal.Convection air(Gc = 2);
        thermal.FixedTemperature room(T = 290);
        thermal.TemperatureSensor thermometer;
        connect(heater.port, heated.port, air.solid, thermometer.port);
        connect(air.fluid, room.port);
        init heated.T = 290;
        simulate { stop = 60; record = (body.T, wall.Q, thermometer.T); }""")
    t = c["time"]
    # within the integrator's rtol (1e-6) of temperatures near 300 K
    assert close(c["body.T"], 300 + 50 * np.exp(-5 * t / 100), 1e-3)
    assert close(c["wall.Q"], 5 * (c["body.T"] - 300), 1e-6)
    assert close(c["thermometer.T"], 290 + 10 * (1 - np.exp(-2 * t / 10)), 1e-3)


# ---- blocks -----------------------------------------------------------------------------------

def test_static_blocks(simulate):
    c = simulate("""
        blocks.Gain gain(k = 3);
        blocks.Add add(k1 = 2, k2 = -1);
        blocks.Sum total(n = 3, k = [1, 2, 3]);
        blocks.Limiter limiter(uMax = 0.5);
        gain.u = sin(time);
        add.u1 = time;
        add.u2 = 1;
        for i in 1:3 { total.u[i] = i*time; }
        limiter.u = sin(time);
        simulate { stop = 7; output = 0.01; record = (gain.y, add.y, total.y, limiter.y); }""")
    t = c["time"]
    assert close(c["gain.y"], 3 * np.sin(t), 1e-10)  # the CSV's 12 digits
    assert close(c["add.y"], 2 * t - 1, 1e-10)
    assert close(c["total.y"], 14 * t, 1e-9)
    assert close(c["limiter.y"], np.clip(np.sin(t), -0.5, 0.5), 1e-10)


def test_dynamic_blocks_against_their_closed_forms(simulate):
    c = simulate("""
        blocks.Integrator integ(k = 2, y_start = 1);
        blocks.FirstOrder lag(k = 3, T = 0.5);
        blocks.TransferFunction tf(na = 2, nb = 1, a = [0.5, 1], b = [3]);
        blocks.TransferFunction lead(na = 2, nb = 2, a = [1, 1], b = [1, 2]);
        blocks.TransferFunction second(na = 3, nb = 1, a = [1, 2, 25], b = [25]);
        blocks.PI ctrl(k = 2, T = 0.5);
        integ.u = 1;
        lag.u = 1;
        tf.u = 1;
        lead.u = 1;
        second.u = 1;
        ctrl.u = 1;
        simulate { stop = 5; output = 0.001;
                   record = (integ.y, lag.y, tf.y, lead.y, second.y, ctrl.y); }""")
    t = c["time"]
    assert close(c["integ.y"], 1 + 2 * t, 1e-9)
    assert close(c["lag.y"], 3 * (1 - np.exp(-t / 0.5)), 1e-5)
    assert close(c["tf.y"], c["lag.y"], 1e-5)  # 3/(0.5 s + 1) is that lag
    assert close(c["lead.y"], 2 - np.exp(-t), 1e-5)  # (s + 2)/(s + 1): 1 at once, then 2
    wd = math.sqrt(24)  # 25/(s^2 + 2 s + 25): zeta = 0.2, omega = 5
    assert close(c["second.y"], 1 - np.exp(-t) * (np.cos(wd * t) + np.sin(wd * t) / wd), 1e-5)
    assert close(c["ctrl.y"], 2 * (1 + t / 0.5), 1e-8)


def test_limited_pid_holds_its_limits_and_reaches_the_setpoint(simulate):
    c = simulate("""
        blocks.LimPID pid(k = 5, Ti = 0.2, Td = 0.05, yMax = 2);
        blocks.FirstOrder plant(k = 1, T = 0.5);
        pid.u_s = 1.5*step(time, 0.1);
        pid.u_m = plant.y;
        plant.u = pid.y;
        simulate { stop = 6; output = 0.001; record = (pid.y, pid.v, plant.y); }""")
    assert np.all(np.abs(c["pid.y"]) <= 2 + 1e-12)
    assert np.any(c["pid.v"] > 2)  # the limit acted
    assert c["plant.y"][-1] == pytest.approx(1.5, abs=1e-4)  # the integral removes the error


def test_on_off_controller_switches_at_the_edges_of_its_band(simulate):
    c = simulate("""
        blocks.OnOffController ctrl(bandwidth = 0.4, pre_y_start = true);
        ctrl.u = sin(2*pi*time);
        ctrl.reference = 0;
        simulate { stop = 2; output = 0.0005; events = true; record = (ctrl.u, ctrl.y); }""")
    u, y = c["ctrl.u"], c["ctrl.y"]
    changes = np.nonzero(np.diff(y))[0]
    assert len(changes) == 4
    for k in changes:
        assert u[k] == pytest.approx(0.2 if y[k] == 1 else -0.2, abs=1e-6)


@pytest.mark.parametrize("kind", [1, 2, 3, 4])
@pytest.mark.parametrize("order", [1, 2, 3, 4])
def test_filter_passes_dc_and_is_3_db_down_at_its_cut_off(simulate, kind, order):
    f = 5.0
    c = simulate(f"""
        blocks.Filter dc(analogFilter = {kind}, order = {order}, f_cut = {f});
        blocks.Filter ac(analogFilter = {kind}, order = {order}, f_cut = {f});
        dc.u = 0.5;
        ac.u = sin(2*pi*{f}*time);
        simulate {{ stop = 6; output = 0.0005; rtol = 1e-8; atol = 1e-12;
                   record = (dc.y, ac.y); }}""")
    assert close(c["dc.y"], 0.5, 1e-9)  # started at rest on its input, and stays there
    late = c["time"] > 4  # the transients have died away
    amplitude = np.max(np.abs(c["ac.y"][late]))
    assert amplitude == pytest.approx(10 ** (-3 / 20), rel=2e-3)


def test_the_tabulated_bessel_coefficients_are_the_bessel_polynomials_roots(simulate):
    """Every digit of blocks.spec's table again: the poles of the Bessel filter of order n
    (scipy), scaled so that the gain is 10^(-3/20) at 1 rad/s."""
    from scipy.optimize import brentq
    from scipy.signal import bessel

    lines, expected = [], []
    for n in range(1, 11):
        _, p, _ = bessel(n, 1, analog=True, output="zpk", norm="delay")
        gain = lambda w: abs(np.prod(-p) / np.prod(1j * w - p))
        p = p / brentq(lambda w: gain(w) - 10 ** (-3 / 20), 1e-6, 100)
        for x in p:
            if abs(x.imag) < 1e-12:
                lines.append(f"cr{n} = bessel_cr({n});")
                expected.append((f"cr{n}", -x.real))
        for i, x in enumerate(sorted((x for x in p if x.imag > 1e-12), key=abs), start=1):
            lines.append(f"c0_{n}_{i} = bessel_c0({n}, {i}); c1_{n}_{i} = bessel_c1({n}, {i});")
            expected += [(f"c0_{n}_{i}", abs(x) ** 2), (f"c1_{n}_{i}", -2 * x.real)]
    names = ", ".join(name for name, _ in expected)
    c = simulate(f"var {names};\n" + "\n".join(lines)
                 + f"\nsimulate {{ stop = 1; output = 1; record = ({names}); }}")
    for name, value in expected:
        assert c[name][0] == pytest.approx(value, rel=1e-11), name  # the CSV's 12 digits


# ---- machines ---------------------------------------------------------------------------------

def test_dc_machine_runs_at_the_speed_its_voltage_and_load_give(simulate):
    c = simulate("""
        machines.DC_PermanentMagnet dcpm;
        electrical.ConstantVoltage supply(V = 100);
        electrical.Ground g;
        rotational.TorqueStep load(stepTorque = -40, startTime = 2);
        connect(supply.p, dcpm.pin_ap);
        connect(supply.n, dcpm.pin_an, g.p);
        connect(dcpm.flange, load.flange);
        init dcpm.la.i = 0;
        init dcpm.inertiaRotor.w = 0;
        init dcpm.inertiaRotor.phi = 0;
        simulate { stop = 4; record = (dcpm.wMechanical, dcpm.ia, dcpm.tauElectrical); }""")
    psi = (100 - 0.05 * 100) / (1425 * 2 * math.pi / 60)
    idle = np.argmin(np.abs(c["time"] - 2)) - 1
    assert c["dcpm.wMechanical"][idle] == pytest.approx(100 / psi, rel=1e-4)
    assert c["dcpm.ia"][-1] == pytest.approx(40 / psi, rel=1e-4)
    assert c["dcpm.wMechanical"][-1] == pytest.approx((100 - 0.05 * 40 / psi) / psi, rel=1e-4)
    assert c["dcpm.tauElectrical"][-1] == pytest.approx(40, rel=1e-4)


# ---- hydraulics -------------------------------------------------------------------------------

def test_volume_pressure_rises_with_its_inflow(simulate):
    c = simulate("""
        hydraulics.Volume v(V = 2e-3, B = 1.5e9, p_start = 1e5);
        hydraulics.FlowSource pump(Q = 1e-6);
        connect(pump.port, v.port);
        simulate { stop = 1; record = (v.p); }""")
    assert close(c["v.p"], 1e5 + 1.5e9 / 2e-3 * 1e-6 * c["time"], 1e-3)


def test_metering_edges_pass_the_turbulent_orifice_flow(simulate):
    c = simulate("""
        hydraulics.SpoolValve4 valve(u0 = 0, A_leak = 0);
        hydraulics.PressureSource supply(p0 = 2e7);
        hydraulics.Tank tank(p0 = 0);
        hydraulics.PressureSource loadA(p0 = 1.2e7);
        hydraulics.PressureSource loadB(p0 = 0.8e7);
        connect(supply.port, valve.P);
        connect(tank.port, valve.T);
        connect(valve.A, loadA.port);
        connect(valve.B, loadB.port);
        valve.z = 1e-4*time;
        simulate { stop = 1; record = (valve.q_PA, valve.q_BT, valve.q_PB, valve.q_A); }""")
    z = 1e-4 * c["time"]
    area = 0.5 * np.pi * 8e-3 * z
    expected = 0.61 * area * np.sqrt(2 * 0.8e7 / 853)  # both edges see 8 MPa
    assert close(c["valve.q_PA"], expected, 1e-6 * np.max(expected))
    assert close(c["valve.q_BT"], expected, 1e-6 * np.max(expected))
    assert close(c["valve.q_PB"], 0, 1e-15)
    assert close(c["valve.q_A"], -expected, 1e-6 * np.max(expected))  # it leaves by A


def test_pipeline_passes_the_laminar_flow_of_its_pressure_difference(simulate):
    c = simulate("""
        hydraulics.PressureSource inlet(p0 = 2e5);
        hydraulics.Tank outlet(p0 = 1e5);
        hydraulics.Pipeline pipe(N = 5, L = 2, d = 0.004, p_start = 2e5);
        connect(inlet.port, pipe.a);
        connect(pipe.b, outlet.port);
        simulate { stop = 0.01; init = steady; record = (pipe.q_a, pipe.p[3]); }""")
    eta = 853 * 32e-6
    expected = 1e5 * np.pi * 0.004 ** 4 / (128 * eta * 2)  # Hagen-Poiseuille
    assert close(c["pipe.q_a"], expected, 1e-9 * expected)
    assert close(c["pipe.p[3]"], 2e5 - 1e5 * 2 / 5, 1e-3)  # linear along the pipe


def test_cylinder_pushes_its_load_onto_the_end_stop(simulate):
    c = simulate("""
        hydraulics.Cylinder cyl(A_a = 1e-3, A_b = 5e-4, s_start = 0.1, stroke = 0.2, d = 500,
                                pa_start = 2e6, pb_start = 1e6);
        hydraulics.PressureSource pa(p0 = 2e6);
        hydraulics.PressureSource pb(p0 = 1e6);
        translational.Mass load(m = 10);
        connect(pa.port, cyl.a);
        connect(pb.port, cyl.b);
        connect(cyl.flange, load.flange_a);
        simulate { stop = 1; output = 0.001; record = (cyl.s, cyl.F_stop, cyl.v); }""")
    force = 2e6 * 1e-3 - 1e6 * 5e-4  # 1500 N against the stop at the end of the stroke
    assert c["cyl.F_stop"][-1] == pytest.approx(-force, rel=1e-6)
    assert c["cyl.s"][-1] == pytest.approx(0.2 + force / 1e8, rel=1e-9)
    early = c["time"] < 0.01  # before it moves far: accelerating, the viscous force still small
    assert np.all(np.diff(c["cyl.v"][early]) > 0)


# ---- the catalogue ----------------------------------------------------------------------------

LIBRARY_FILES = [LIBRARY / f"{name}.spec" for name in (
    "electrical", "translational", "rotational", "thermal", "blocks", "machines", "heatflow",
    "powerconverters/DCDC", "powerconverters/DCDC/Control", "powerconverters/DCAC",
    "powerconverters/ACDC")] + [LIBRARY / "hydraulics" / f"{name}.spec"
                                for name in ("circuit", "datasheet")]


@pytest.mark.parametrize("path", LIBRARY_FILES, ids=lambda p: p.stem)
def test_every_component_is_documented_with_units_and_listed(path):
    from polesynth.compiler.front.resolve import load_program

    program, reporter = load_program(str(path))
    assert not reporter.has_errors
    catalogue = (ROOT / "docs" / "library.md").read_text()
    own = [t for t in program.types.values() if t.file == str(path)]
    assert own
    for ctype in own:
        short = ctype.name.rsplit(".", 1)[-1]
        assert ctype.decl.doc, short
        assert f"| `{short}` |" in catalogue, short
        if path.stem != "blocks":  # signals carry no units of their own
            for name, var in ctype.vars.items():
                assert var.unit is not None, f"{short}.{name} has no unit"
