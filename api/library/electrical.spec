// Analog electrical elements: pins carry the potential and, as a flow, the current that enters
// the component there.

package electrical;

/// Two pins and one current through them (Modelica's OnePort): `v = p.v - n.v`, the current `i`
/// enters at p and leaves at n. The elements below extend it.
component OnePort {
    var v [V] "voltage drop from p to n", i [A] "current from p to n", v_p [V] "potential of p",
        i_p [A] "current into p", v_n [V] "potential of n", i_n [A] "current into n";
    pole p = (v_p, flow i_p);
    pole n = (v_n, flow i_n);
    v = v_p - v_n;
    i = i_p;
    i_p + i_n = 0;
}

/// A linear resistor: `v = R*i`, `v = p.v - n.v`, the current `i` from p to n.
component Resistor extends OnePort {
    param R = 1 [Ohm] "resistance";
    v = R*i;
}

/// A linear capacitor: `C*der(v) = i`.
component Capacitor extends OnePort {
    param C = 1 [F] "capacitance";
    i = C*der(v);
}

/// A linear inductor: `L*der(i) = v`.
component Inductor extends OnePort {
    param L = 1 [H] "inductance";
    L*der(i) = v;
}

/// The reference potential, 0 V.
component Ground {
    var v [V], i [A];
    pole p = (v, flow i);
    v = 0;
}

/// A voltage step: `offset` before `startTime`, `offset + V` from then on.
component StepVoltage extends OnePort {
    param V = 1 [V] "height of the step";
    param offset = 0 [V] "voltage before the step";
    param startTime = 0 [s] "time of the step";
    v = offset + V*step(time, startTime);
}

/// A constant voltage source.
component ConstantVoltage extends OnePort {
    param V = 1 [V] "voltage";
    v = V;
}

/// A resistor whose resistance follows its temperature, `R = R_ref*(1 + alpha*(T - T_ref))`,
/// and whose losses leave through its heat port.
component HeatingResistor extends OnePort {
    param R_ref = 1 [Ohm] "resistance at T_ref";
    param T_ref = 300.15 [K] "reference temperature";
    param alpha = 0 [1/K] "temperature coefficient of the resistance";
    var R [Ohm] "resistance", T [K] "temperature of the heat port",
        Q [W] "heat flow into the heat port";
    pole heatPort = (T, flow Q);
    R = R_ref*(1 + alpha*(T - T_ref));
    v = R*i;
    Q = -v*i;
}

/// An ideal switch that opens when its input `control` is 1: a resistance `Ron` closed, a
/// conductance `Goff` open.
component IdealOpeningSwitch extends OnePort {
    param Ron = 1e-5 [Ohm] "resistance when closed";
    param Goff = 1e-5 [S] "conductance when open";
    var control [1] "1: open, 0: closed (the input)";
    i = (if control > 0.5 then Goff*v else v/Ron);
}

/// A sine voltage: `offset + V*sin(2*pi*f*(time - startTime) + phase)` from `startTime`,
/// `offset` before.
component SineVoltage extends OnePort {
    param V = 1 [V] "amplitude";
    param f = 1 [Hz] "frequency";
    param phase = 0 [rad] "phase";
    param offset = 0 [V] "voltage offset";
    param startTime = 0 [s] "time the sine begins";
    v = offset + V*step(time, startTime)*sin(2*pi*f*(time - startTime) + phase);
}

/// A current source: the current `I` flows through it from p to n.
component ConstantCurrent extends OnePort {
    param I = 1 [A] "current";
    i = I;
}

/// An ideal diode with a knee: conducting (forward resistance `Ron`) where its parameter `s`
/// is positive, blocking (conductance `Goff`) where it is negative; the switching is an event.
component IdealDiode extends OnePort {
    param Ron = 1e-5 [Ohm] "forward resistance";
    param Goff = 1e-5 [S] "backward conductance";
    param Vknee = 0 [V] "forward threshold voltage";
    const unitVoltage = 1 [V];
    const unitCurrent = 1 [A];
    var s [1] "parameter of the curve: volts while blocking, amperes while conducting";
    v = s*(if s < 0 then unitVoltage else Ron*unitCurrent) + Vknee;
    i = s*(if s < 0 then Goff*unitVoltage else unitCurrent) + Goff*Vknee;
}

/// A voltage source driven by a signal: `v` is its input.
component SignalVoltage extends OnePort {
}

/// A current source driven by a signal: `i` is its input.
component SignalCurrent extends OnePort {
}

/// A voltage ramp: `offset` before `startTime`, rising by `V` during `duration`, then held.
component RampVoltage extends OnePort {
    param V = 1 [V] "height of the ramp";
    param duration = 1 [s] "duration of the ramp";
    param offset = 0 [V] "voltage before the ramp";
    param startTime = 0 [s] "start of the ramp";
    v = offset + V*ramp(time, startTime, startTime + duration);
}

/// A pulse voltage: `offset + V` for `width` in every `period` from `startTime`, else `offset`.
component PulseVoltage extends OnePort {
    param V = 1 [V] "height of the pulses";
    param width = 0.5 [s] "duration of a pulse";
    param period = 1 [s] "period of the pulses";
    param offset = 0 [V] "voltage between the pulses";
    param startTime = 0 [s] "start of the first pulse";
    v = offset + V*pulse(time, width, period, startTime);
}

/// A voltage through a table of `n` points in time, linear between them and held outside
/// (each point a corner the integrator steps onto).
component TableVoltage extends OnePort {
    const npoints = 2 "number of points";
    param times[npoints] = [0, 1] [s] "times of the points, increasing";
    param values[npoints] = [0, 1] [V] "voltages at the points";
    v = interp(time, times, values);
}

/// A current through a table of `n` points in time, linear between them and held outside.
component TableCurrent extends OnePort {
    const npoints = 2 "number of points";
    param times[npoints] = [0, 1] [s] "times of the points, increasing";
    param values[npoints] = [0, 1] [A] "currents at the points";
    i = interp(time, times, values);
}

/// A current step: `offset` before `startTime`, `offset + I` from then on.
component StepCurrent extends OnePort {
    param I = 1 [A] "height of the step";
    param offset = 0 [A] "current before the step";
    param startTime = 0 [s] "time of the step";
    i = offset + I*step(time, startTime);
}

/// A sine current: `offset + I*sin(2*pi*f*(time - startTime) + phase)` from `startTime`.
component SineCurrent extends OnePort {
    param I = 1 [A] "amplitude";
    param f = 1 [Hz] "frequency";
    param phase = 0 [rad] "phase";
    param offset = 0 [A] "current offset";
    param startTime = 0 [s] "time the sine begins";
    i = offset + I*step(time, startTime)*sin(2*pi*f*(time - startTime) + phase);
}

/// An ideal switch that closes when its input `control` is 1: a conductance `Goff` open, a
/// resistance `Ron` closed.
component IdealClosingSwitch extends OnePort {
    param Ron = 1e-5 [Ohm] "resistance when closed";
    param Goff = 1e-5 [S] "conductance when open";
    var control [1] "1: closed, 0: open (the input)";
    i = (if control > 0.5 then v/Ron else Goff*v);
}

/// A voltmeter: the voltage `v` between its pins, no current.
component VoltageSensor extends OnePort {
    i = 0;
}

/// An ammeter: the current `i` through it, no voltage drop.
component CurrentSensor extends OnePort {
    v = 0;
}

/// An ideal operational amplifier (a nullor): no voltage and no current between the inputs,
/// the output takes whatever current the circuit needs against the ground.
component IdealOpAmp {
    var v_in [V] "voltage between the inputs", v_p [V], i_p [A], v_n [V], i_n [A],
        v_out [V] "output voltage against ground", i_out [A] "current into the output";
    pole p = (v_p, flow i_p);
    pole n = (v_n, flow i_n);
    pole out = (v_out, flow i_out);
    v_in = v_p - v_n;
    v_in = 0;
    i_p = 0;
    i_n = 0;
}

/// An operational amplifier of finite gain whose output saturates at the supply voltages:
/// `v_out = min(max(V0*v_in, Vns), Vps)`, no input current.
component LimitedOpAmp {
    param V0 = 15000 "open-loop gain";
    param Vps = 15 [V] "positive supply (upper output limit)";
    param Vns = -15 [V] "negative supply (lower output limit)";
    var v_in [V] "voltage between the inputs", v_p [V], i_p [A], v_n [V], i_n [A],
        v_out [V] "output voltage against ground", i_out [A] "current into the output";
    pole p = (v_p, flow i_p);
    pole n = (v_n, flow i_n);
    pole out = (v_out, flow i_out);
    v_in = v_p - v_n;
    v_out = min(max(V0*v_in, Vns), Vps);
    i_p = 0;
    i_n = 0;
}
