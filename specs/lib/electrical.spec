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
    var control "1: open, 0: closed (the input)";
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
    var s "parameter of the curve";
    v = s*(if s < 0 then 1 else Ron) + Vknee;
    i = s*(if s < 0 then Goff else 1) + Goff*Vknee;
}
