// Analog electrical elements (Modelica.Electrical.Analog): pins carry the potential and, as a
// flow, the current that enters the component there. The names, parameters and defaults are
// the MSL's; where the MSL has an optional connector (`useHeatPort`, `useSupply`, a constant
// instead of an input), the option is a structural constant and the pole is always there:
// unused, it carries no flow and the element's own equations fix its potential.

package electrical;

/// The exponential function continued linearly above `maxexp` (the MSL's
/// Semiconductors.exlin): `exp(x)` up to `maxexp`, then the tangent there.
fn exlin(x, maxexp) = if noEvent(x > maxexp) then exp(maxexp)*(1 + x - maxexp)
                      else exp(min(x, maxexp));

// ---- interfaces ------------------------------------------------------------------------------

/// Two pins and one current through them (Modelica's OnePort): `v = p.v - n.v`, the current `i`
/// enters at p and leaves at n. The elements below extend it.
component OnePort {
    var v [V] "voltage drop from p to n", i [A] "current from p to n", v_p [V] "potential of p",
        i_p [A] "current into p", v_n [V] "potential of n", i_n [A] "current into n";
    pole p = (v_p, flow i_p) at left;
    pole n = (v_n, flow i_n) at right;
    v = v_p - v_n;
    i = i_p;
    i_p + i_n = 0;
}

/// A OnePort with the MSL's conditional heat port (Interfaces.ConditionalHeatPort): with
/// `useHeatPort` the element is at its port's temperature `T_heatPort` and its `LossPower`
/// leaves through the port (`heatPort.Q_flow = -LossPower`); without, it is at the fixed
/// temperature `T` and the port carries nothing. The elements with a heat port extend it.
component ConditionalHeatPort extends OnePort {
    const Boolean useHeatPort = false "= true, if heatPort is enabled";
    param T = 293.15 [K] "fixed device temperature if useHeatPort = false";
    var LossPower [W] "loss power leaving the component via heatPort",
        T_heatPort [K] "temperature of the element", heatPort_T [K] "temperature of heatPort",
        heatPort_Q_flow [W] "heat flow into the element at heatPort";
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    T_heatPort = heatPort_T;
    0 = if useHeatPort then heatPort_Q_flow + LossPower else heatPort_T - T;
}

/// Two ports of two pins each, a current through each (the MSL's Interfaces.TwoPort):
/// `v1 = p1.v - n1.v`, `i1` into p1 and out of n1; `v2`, `i2` likewise at p2, n2.
component TwoPort {
    var v1 [V] "voltage drop of port 1", i1 [A] "current into p1", v2 [V] "voltage drop of port 2",
        i2 [A] "current into p2", v_p1 [V], i_p1 [A], v_n1 [V], i_n1 [A], v_p2 [V], i_p2 [A],
        v_n2 [V], i_n2 [A];
    pole p1 = (v_p1, flow i_p1) at left;
    pole n1 = (v_n1, flow i_n1) at left;
    pole p2 = (v_p2, flow i_p2) at right;
    pole n2 = (v_n2, flow i_n2) at right;
    v1 = v_p1 - v_n1;
    v2 = v_p2 - v_n2;
    i1 = i_p1;
    i2 = i_p2;
    i_p1 + i_n1 = 0;
    i_p2 + i_n2 = 0;
}

// ---- basic -----------------------------------------------------------------------------------

/// A linear resistor (the MSL's Basic.Resistor): `v = R_actual*i`, its resistance following the
/// temperature, `R_actual = R*(1 + alpha*(T_heatPort - T_ref))`; `LossPower = v*i`, leaving
/// through the heat port where `useHeatPort`.
component Resistor extends ConditionalHeatPort {
    param R = 1 [Ohm] "resistance at temperature T_ref";
    param T_ref = 300.15 [K] "reference temperature";
    param alpha = 0 [1/K] "temperature coefficient of resistance";
    param T = T_ref [K] "fixed device temperature if useHeatPort = false";
    var R_actual [Ohm] "actual resistance";
    R_actual = R*(1 + alpha*(T_heatPort - T_ref));
    v = R_actual*i;
    LossPower = v*i;
}

/// A linear conductor (the MSL's Basic.Conductor): `i = G_actual*v`,
/// `G_actual = G/(1 + alpha*(T_heatPort - T_ref))`; `LossPower = v*i`.
component Conductor extends ConditionalHeatPort {
    param G = 1 [S] "conductance at temperature T_ref";
    param T_ref = 300.15 [K] "reference temperature";
    param alpha = 0 [1/K] "temperature coefficient of conductance";
    param T = T_ref [K] "fixed device temperature if useHeatPort = false";
    var G_actual [S] "actual conductance";
    G_actual = G/(1 + alpha*(T_heatPort - T_ref));
    i = G_actual*v;
    LossPower = v*i;
}

/// A resistor whose resistance is an input (the MSL's Basic.VariableResistor):
/// `v = R_actual*i`, `R_actual = R*(1 + alpha*(T_heatPort - T_ref))`, `R` given by a signal.
component VariableResistor extends ConditionalHeatPort {
    param T_ref = 300.15 [K] "reference temperature";
    param alpha = 0 [1/K] "temperature coefficient of resistance";
    param T = T_ref [K] "fixed device temperature if useHeatPort = false";
    var R [Ohm] "resistance at T_ref (the input)", R_actual [Ohm] "actual resistance";
    R_actual = R*(1 + alpha*(T_heatPort - T_ref));
    v = R_actual*i;
    LossPower = v*i;
}

/// A conductor whose conductance is an input (the MSL's Basic.VariableConductor):
/// `i = G_actual*v`, `G_actual = G/(1 + alpha*(T_heatPort - T_ref))`, `G` given by a signal.
component VariableConductor extends ConditionalHeatPort {
    param T_ref = 300.15 [K] "reference temperature";
    param alpha = 0 [1/K] "temperature coefficient of conductance";
    param T = T_ref [K] "fixed device temperature if useHeatPort = false";
    var G [S] "conductance at T_ref (the input)", G_actual [S] "actual conductance";
    G_actual = G/(1 + alpha*(T_heatPort - T_ref));
    i = G_actual*v;
    LossPower = v*i;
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

/// An inductor that saturates (the MSL's Basic.SaturatingInductor): the flux
/// `Psi = Linf*i + (Lzer - Linf)*Ipar*atan(i/Ipar)`, `v = der(Psi)`, so the inductance falls from
/// `Lzer` near zero current through `Lnom` at `Inom` towards `Linf`; `Ipar` solves
/// `(Lnom - Linf)/(Lzer - Linf) = Ipar/Inom*(pi/2 - atan(Ipar/Inom))` once, and `Lact = Psi/i`.
component SaturatingInductor extends OnePort {
    param Inom = 1 [A] "nominal current";
    param Lnom = 1 [H] "nominal inductance at the nominal current";
    param Lzer = 2*Lnom [H] "inductance near current = 0";
    param Linf = Lnom/2 [H] "inductance at large currents";
    var Lact [H] "present (secant) inductance", Psi [Wb] "present flux",
        Ipar [A] "current of the atan characteristic";
    state i;
    init Ipar = Inom/10;
    assert Lzer > Lnom "Lzer has to be > Lnom";
    assert Linf < Lnom "Linf has to be < Lnom";
    (Lnom - Linf)/(Lzer - Linf) = Ipar/Inom*(pi/2 - atan(Ipar/Inom));
    Lact = Linf + (Lzer - Linf)*(if noEvent(abs(i)/Ipar < 1e-60) then 1 else atan(i/Ipar)/(i/Ipar));
    Psi = Linf*i + (Lzer - Linf)*Ipar*atan(i/Ipar);
    v = der(Psi);
}

/// A transformer of two coupled inductors (the MSL's Basic.Transformer):
/// `v1 = L1*der(i1) + M*der(i2)`, `v2 = M*der(i1) + L2*der(i2)` (written, as there, through
/// `dv = v1 - v2`).
component Transformer extends TwoPort {
    param L1 = 1 [H] "primary inductance";
    param L2 = 1 [H] "secondary inductance";
    param M = 1 [H] "coupling inductance";
    var dv [V] "v1 - v2";
    v1 = L1*der(i1) + M*der(i2);
    dv = (L1 - M)*der(i1) + (M - L2)*der(i2);
    v2 = v1 - dv;
}

/// The reference potential, 0 V.
component Ground {
    var v [V], i [A];
    pole p = (v, flow i) at top;
    v = 0;
}

/// A resistor whose resistance follows its temperature, `R = R_ref*(1 + alpha*(T - T_ref))`,
/// and whose losses leave through its heat port.
component HeatingResistor extends OnePort {
    param R_ref = 1 [Ohm] "resistance at T_ref";
    param T_ref = 300.15 [K] "reference temperature";
    param alpha = 0 [1/K] "temperature coefficient of the resistance";
    var R [Ohm] "resistance", T [K] "temperature of the heat port",
        Q [W] "heat flow into the heat port";
    pole heatPort = (T, flow Q) at bottom;
    R = R_ref*(1 + alpha*(T - T_ref));
    v = R*i;
    Q = -v*i;
}

// ---- ideal -----------------------------------------------------------------------------------

/// An ideal transformer core (the MSL's Ideal.IdealTransformer): `v1 = n*v2`, and the
/// magnetizing current `im1 = i1 + i2/n` is 0, or with `considerMagnetization` flows through
/// the magnetizing inductance, `v1 = Lm1*der(im1)`.
component IdealTransformer extends TwoPort {
    param n = 1 [1] "turns ratio primary:secondary voltage";
    const Boolean considerMagnetization = false "choice of considering magnetization";
    param Lm1 = 1 [H] "magnetization inductance w.r.t. the primary side";
    var im1 [A] "magnetization current w.r.t. the primary side",
        psim1 [Wb] "magnetic flux w.r.t. the primary side";
    im1 = i1 + i2/n;
    psim1 = if considerMagnetization then Lm1*im1 else 0;
    0 = if considerMagnetization then v1 - Lm1*der(im1) else im1;
    v1 = n*v2;
}

/// An ideal diode with a knee: conducting (forward resistance `Ron`) where its parameter `s`
/// is positive, blocking (conductance `Goff`) where it is negative; the switching is an event.
/// `LossPower = v*i`, through the heat port where `useHeatPort`.
component IdealDiode extends ConditionalHeatPort {
    param Ron = 1e-5 [Ohm] "forward resistance";
    param Goff = 1e-5 [S] "backward conductance";
    param Vknee = 0 [V] "forward threshold voltage";
    const unitVoltage = 1 [V];
    const unitCurrent = 1 [A];
    var s [1] "parameter of the curve: volts while blocking, amperes while conducting";
    v = s*(if s < 0 then unitVoltage else Ron*unitCurrent) + Vknee;
    i = s*(if s < 0 then Goff*unitVoltage else unitCurrent) + Goff*Vknee;
    LossPower = v*i;
}

/// The ideal semiconductor of the thyristors (the MSL's Interfaces.IdealSemiconductor): on the
/// characteristic's parameter `s`, `v = s*(if off then 1 else Ron) + Vknee`,
/// `i = s*(if off then Goff else 1) + Goff*Vknee` (volts and amperes); the Boolean `off`,
/// true at the start, is the extending element's discrete equation.
component IdealSemiconductor extends ConditionalHeatPort {
    param Ron = 1e-5 [Ohm] "forward state-on differential resistance (closed resistance)";
    param Goff = 1e-5 [S] "backward state-off conductance (opened conductance)";
    param Vknee = 0 [V] "forward threshold voltage";
    const unitVoltage = 1 [V];
    const unitCurrent = 1 [A];
    discrete Boolean off = true [1] "switching state";
    var s [1] "position on the characteristic: volts while off, amperes while on";
    v = s*(if off then unitVoltage else Ron*unitCurrent) + Vknee;
    i = s*(if off then Goff*unitVoltage else unitCurrent) + Goff*Vknee;
    LossPower = v*i;
}

/// An ideal thyristor (the MSL's Ideal.IdealThyristor): it turns on while `fire` holds and it
/// is forward biased, and stays on until its current falls through zero:
/// `off = s < 0 or pre(off) and not fire`.
component IdealThyristor extends IdealSemiconductor {
    discrete Boolean fire [1] "the firing signal (the input)";
    off = s < 0 or pre(off) and not fire;
}

/// An ideal GTO thyristor (the MSL's Ideal.IdealGTOThyristor): on while `fire` holds and it is
/// forward biased, off as soon as `fire` falls: `off = s < 0 or not fire`.
component IdealGTOThyristor extends IdealSemiconductor {
    discrete Boolean fire [1] "the firing signal (the input)";
    off = s < 0 or not fire;
}

/// An ideal switch that opens when its Boolean input `control` is true (the MSL's
/// Ideal.IdealOpeningSwitch): a resistance `Ron` closed, a conductance `Goff` open.
component IdealOpeningSwitch extends OnePort {
    param Ron = 1e-5 [Ohm] "resistance when closed";
    param Goff = 1e-5 [S] "conductance when open";
    discrete Boolean control [1] "true: open, false: closed (the input)";
    i = (if control then Goff*v else v/Ron);
}

/// An ideal switch that closes when its Boolean input `control` is true (the MSL's
/// Ideal.IdealClosingSwitch): a conductance `Goff` open, a resistance `Ron` closed.
component IdealClosingSwitch extends OnePort {
    param Ron = 1e-5 [Ohm] "resistance when closed";
    param Goff = 1e-5 [S] "conductance when open";
    discrete Boolean control [1] "true: closed, false: open (the input)";
    i = (if control then v/Ron else Goff*v);
}

/// An ideal two-way switch (the MSL's Ideal.IdealTwoWaySwitch): the Boolean `control` connects
/// p to n2 (true) or to n1 (false), each path a resistance `Ron` closed and a conductance
/// `Goff` open; `LossPower` the power it takes, through the heat port where `useHeatPort`.
component IdealTwoWaySwitch {
    param Ron = 1e-5 [Ohm] "closed switch resistance";
    param Goff = 1e-5 [S] "opened switch conductance";
    const Boolean useHeatPort = false "= true, if heatPort is enabled";
    param T = 293.15 [K] "fixed device temperature if useHeatPort = false";
    const unitVoltage = 1 [V];
    const unitCurrent = 1 [A];
    discrete Boolean control [1] "true: p--n2 connected, false: p--n1 connected (the input)";
    var v_p [V], i_p [A], v_n1 [V], i_n1 [A], v_n2 [V], i_n2 [A],
        s1 [1] "position on the characteristic of p--n1", s2 [1] "... of p--n2",
        LossPower [W] "loss power leaving the component via heatPort",
        T_heatPort [K] "temperature of the element", heatPort_T [K], heatPort_Q_flow [W];
    pole p = (v_p, flow i_p) at left;
    pole n1 = (v_n1, flow i_n1) at right;
    pole n2 = (v_n2, flow i_n2) at right;
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    0 = i_p + i_n1 + i_n2;
    v_p - v_n1 = s1*(if control then unitVoltage else Ron*unitCurrent);
    i_n1 = -s1*(if control then Goff*unitVoltage else unitCurrent);
    v_p - v_n2 = s2*(if control then Ron*unitCurrent else unitVoltage);
    i_n2 = -s2*(if control then unitCurrent else Goff*unitVoltage);
    LossPower = i_p*v_p + i_n1*v_n1 + i_n2*v_n2;
    T_heatPort = heatPort_T;
    0 = if useHeatPort then heatPort_Q_flow + LossPower else heatPort_T - T;
}

/// The MSL 3.2 name of `IdealTwoWaySwitch`, kept for one release.
component IdealCommutingSwitch extends IdealTwoWaySwitch {
}

/// An ideal switch with a simple arc (the MSL's Interfaces.IdealSwitchWithArc): closed,
/// `v = Ron*i`; from the instant `off` turns true an arc holds
/// `v = vArc*sign(i)`, `vArc = min(Vmax, V0 + dVdt*(time - tSwitch))`, until the current has
/// fallen to `abs(i) <= abs(v)*Goff` (`quenched`, written with `vArc` for `abs(v)`, which it
/// is while the arc burns), then `i = Goff*v`. CloserWithArc and OpenerWithArc give `off`
/// from their `control`.
component IdealSwitchWithArc extends ConditionalHeatPort {
    param Ron = 1e-5 [Ohm] "closed switch resistance";
    param Goff = 1e-5 [S] "opened switch conductance";
    param V0 = 30 [V] "initial arc voltage";
    param dVdt = 10e3 [V/s] "arc voltage slope";
    param Vmax = 60 [V] "max. arc voltage";
    const tNever = -1e300 [s] "-inf, the start value of tSwitch";
    const unitResistance = 1 [Ohm];
    discrete Boolean off = true [1] "off-state (but maybe not quenched)";
    discrete Boolean quenched = true [1] "the arc is quenched (if the switch is off)";
    discrete tSwitch = tNever [s] "last switch-off instant";
    when edge(off) { tSwitch := time; }
    var vArc [V] "the arc voltage, abs(v) while the arc burns";
    vArc = min(Vmax, V0 + dVdt*(time - tSwitch));
    quenched = off and (abs(i) <= vArc*Goff or pre(quenched));
    0 = if off then (if quenched then (i - Goff*v)*unitResistance else v - vArc*sign(i))
        else v - Ron*i;
    LossPower = v*i;
}

/// An ideal closing switch with an arc (the MSL's Ideal.CloserWithArc): `off = not control`.
component CloserWithArc extends IdealSwitchWithArc {
    discrete Boolean control [1] "true: p--n connected, false: switch open (the input)";
    off = not control;
}

/// An ideal opening switch with an arc (the MSL's Ideal.OpenerWithArc): `off = control`.
component OpenerWithArc extends IdealSwitchWithArc {
    discrete Boolean control [1] "false: p--n connected, true: switch open (the input)";
    off = control;
}

/// An ideal operational amplifier with 3 pins (the MSL's Ideal.IdealOpAmp3Pin, a nullor): no
/// voltage and no current between the inputs, the output takes whatever current the circuit
/// needs against the ground.
component IdealOpAmp3Pin {
    var v_in [V] "voltage between the inputs", v_p [V], i_p [A], v_n [V], i_n [A],
        v_out [V] "output voltage against ground", i_out [A] "current into the output";
    pole in_p = (v_p, flow i_p) at left;
    pole in_n = (v_n, flow i_n) at left;
    pole out = (v_out, flow i_out) at right;
    v_in = v_p - v_n;
    v_in = 0;
    i_p = 0;
    i_n = 0;
}

/// The old `IdealOpAmp`: the MSL's IdealOpAmp3Pin with the old pole names p, n and out, kept
/// for one release (the MSL's IdealOpAmp has four pins).
component IdealOpAmp {
    var v_in [V] "voltage between the inputs", v_p [V], i_p [A], v_n [V], i_n [A],
        v_out [V] "output voltage against ground", i_out [A] "current into the output";
    pole p = (v_p, flow i_p) at left;
    pole n = (v_n, flow i_n) at left;
    pole out = (v_out, flow i_out) at right;
    v_in = v_p - v_n;
    v_in = 0;
    i_p = 0;
    i_n = 0;
}

/// An ideal operational amplifier limited by the potentials of its pins VMax and VMin (the
/// MSL's Ideal.IdealOpAmpLimited): on the parameter `s`, the input voltage is 0 while
/// `-1 <= s <= 1` and the output between the limits, `(VMax - VMin)*s/2 + (VMax + VMin)/2`;
/// beyond, the output is at a limit and the input voltage free. No current at the inputs and
/// the limit pins.
component IdealOpAmpLimited {
    const unitVoltage = 1 [V];
    var vin [V] "input voltage", s [1] "position on the characteristic", v_inp [V], i_inp [A],
        v_inn [V], i_inn [A], v_out [V] "output voltage against ground",
        i_out [A] "current into the output", v_max [V] "potential of VMax", i_max [A],
        v_min [V] "potential of VMin", i_min [A];
    pole in_p = (v_inp, flow i_inp) at left;
    pole in_n = (v_inn, flow i_inn) at left;
    pole out = (v_out, flow i_out) at right;
    pole VMax = (v_max, flow i_max) at top;
    pole VMin = (v_min, flow i_min) at bottom;
    i_inp = 0;
    i_inn = 0;
    i_max = 0;
    i_min = 0;
    vin = v_inp - v_inn;
    vin = unitVoltage*(if s < -1 then s + 1 else if s > 1 then s - 1 else 0);
    v_out = (if s < -1 then v_min else if s > 1 then v_max
             else (v_max - v_min)*s/2 + (v_max + v_min)/2);
}

/// An operational amplifier of finite gain whose output saturates at the supply voltages (the
/// MSL's Ideal.OpAmpLimited): `v_out = min(vps, max(vns, v_int))`, `v_int = V0*v_in` (with
/// `useFirstOrder`, `Tau*der(v_int) = V0*v_in - v_int` from the limited value at the start);
/// the supply `Vps`, `Vns`, or with `useSupply` the potentials of the pins s_p and s_n, which
/// carry the supply current. No input current. (The MSL's saturation indicators satPos and
/// satNeg, Booleans that only add events, are left out.)
component OpAmpLimited {
    param V0 = 15000 [1] "no-load amplification";
    const Boolean useSupply = false "use the supply pins (otherwise a constant supply)";
    param Vps = 15 [V] "positive supply voltage";
    param Vns = -15 [V] "negative supply voltage";
    const Boolean useFirstOrder = false "a first-order rise of the output voltage";
    const nFirstOrder = (if useFirstOrder then 1 else 0);
    param Tau = 1e-5 [s] "time constant of the first-order rise";
    var vps [V] "positive supply voltage", vns [V] "negative supply voltage",
        v_in [V] "input voltage difference", v_int [V] "intermediate voltage",
        v_out [V] "output voltage to ground", i_out [A] "current into the output",
        p_in [W] "input power", p_out [W] "output power", p_s [W] "supply power",
        i_s [A] "supply current", v_p [V], i_p [A], v_n [V], i_n [A], v_sp [V], i_sp [A],
        v_sn [V], i_sn [A];
    pole in_p = (v_p, flow i_p) at left;
    pole in_n = (v_n, flow i_n) at left;
    pole out = (v_out, flow i_out) at right;
    pole s_p = (v_sp, flow i_sp) at top;
    pole s_n = (v_sn, flow i_sn) at bottom;
    vps = if useSupply then v_sp else Vps;
    vns = if useSupply then v_sn else Vns;
    0 = if useSupply then i_sp - i_s else v_sp - vps;
    0 = if useSupply then i_sn + i_s else v_sn - vns;
    assert vps > vns "OpAmp supply voltages are not consistent";
    i_p = 0;
    i_n = 0;
    v_in = v_p - v_n;
    0 = if useFirstOrder then Tau*der(v_int) - (V0*v_in - v_int) else v_int - V0*v_in;
    initial { for k in 1:nFirstOrder { v_int = min(vps, max(vns, V0*v_in)); } }
    v_out = min(vps, max(vns, v_int));
    p_in = v_p*i_p + v_n*i_n;
    p_out = v_out*i_out;
    p_s = -(p_in + p_out);
    i_s = p_s/(vps - vns);
}

/// The old name of `OpAmpLimited` (without supply pins and first order), with the old pole
/// names p, n and out, kept for one release: `v_out = min(max(V0*v_in, Vns), Vps)`, no input
/// current.
component LimitedOpAmp {
    param V0 = 15000 "open-loop gain";
    param Vps = 15 [V] "positive supply (upper output limit)";
    param Vns = -15 [V] "negative supply (lower output limit)";
    var v_in [V] "voltage between the inputs", v_p [V], i_p [A], v_n [V], i_n [A],
        v_out [V] "output voltage against ground", i_out [A] "current into the output";
    pole p = (v_p, flow i_p) at left;
    pole n = (v_n, flow i_n) at left;
    pole out = (v_out, flow i_out) at right;
    v_in = v_p - v_n;
    v_out = min(max(V0*v_in, Vns), Vps);
    i_p = 0;
    i_n = 0;
}

// ---- semiconductors --------------------------------------------------------------------------

/// A diode of exponential characteristic (the MSL's Semiconductors.Diode):
/// `i = Ids*(exlin(v/Vt, Maxexp) - 1) + v/R`, the exponential continued linearly above
/// `Maxexp`; with `useTemperatureDependency` the voltage equivalent is `N*k*T/q` at the heat
/// port's temperature and the saturation current scales as
/// `(T/TNOM)^(XTI/N)*exp((T/TNOM - 1)*EG/(N*vt_t))`. `LossPower = v*i`; the heat port is used
/// where `useHeatPort` (by default where `useTemperatureDependency`).
component Diode extends OnePort {
    param Ids = 1e-6 [A] "saturation current";
    const Boolean useTemperatureDependency = false "the current depends on the temperature";
    param Vt = 0.04 [V] "voltage equivalent of temperature (kT/qn)";
    param Maxexp = 15 [1] "max. exponent for linear continuation";
    param R = 1e8 [Ohm] "parallel ohmic resistance";
    param EG = 1.11 [V] "activation energy (in eV, per elementary charge)";
    param N = 1 [1] "emission coefficient";
    param TNOM = 300.15 [K] "parameter measurement temperature";
    param XTI = 3 [1] "temperature exponent of the saturation current";
    const Boolean useHeatPort = useTemperatureDependency "= true, if heatPort is enabled";
    param T = 293.15 [K] "fixed device temperature if useHeatPort = false";
    const k = 1.380649e-23 [J/K] "Boltzmann constant";
    const q = 1.602176634e-19 [C] "elementary charge";
    var vt_t [V] "temperature voltage", id [A] "diode current", aux [1], auxp [1],
        LossPower [W] "loss power leaving the component via heatPort",
        T_heatPort [K] "temperature of the element", heatPort_T [K], heatPort_Q_flow [W];
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    T_heatPort = heatPort_T;
    0 = if useHeatPort then heatPort_Q_flow + LossPower else heatPort_T - T;
    vt_t = k*T_heatPort/q;
    id = Ids*(exlin(v/(if useTemperatureDependency then N*vt_t else Vt), Maxexp) - 1);
    aux = (T_heatPort/TNOM - 1)*EG/(N*vt_t);
    auxp = exp(aux);
    i = (if useTemperatureDependency then id*(T_heatPort/TNOM)^(XTI/N)*auxp else id) + v/R;
    LossPower = i*v;
}

/// A Zener diode with three working areas (the MSL's Semiconductors.ZDiode): forward
/// `Ids*(exp(v/Vt) - 1)`, in breakthrough `-Ibv*exp(-(v + Bv)/(Nbv*Vt))` beyond the Zener
/// voltage `Bv`, each exponential continued linearly past `Maxexp`, plus `v/R`;
/// `LossPower = v*i`.
component ZDiode extends ConditionalHeatPort {
    param Ids = 1e-6 [A] "saturation current";
    param Vt = 0.04 [V] "voltage equivalent of temperature (kT/qn)";
    param Maxexp = 30 [1] "max. exponent for linear continuation";
    param R = 1e8 [Ohm] "parallel ohmic resistance";
    param Bv = 5.1 [V] "breakthrough voltage = Zener voltage";
    param Ibv = 0.7 [A] "breakthrough knee current";
    param Nbv = 0.74 [1] "breakthrough emission coefficient";
    i = (if noEvent(v > Maxexp*Vt) then Ids*(exp(Maxexp)*(1 + v/Vt - Maxexp) - 1) + v/R
         else if noEvent(v + Bv < -Maxexp*(Nbv*Vt)) then
             -Ids - Ibv*exp(Maxexp)*(1 - (v + Bv)/(Nbv*Vt) - Maxexp) + v/R
         else Ids*(exp(min(v/Vt, Maxexp)) - 1)
              - Ibv*exp(min(-(v + Bv)/(Nbv*Vt), Maxexp)) + v/R);
    LossPower = v*i;
}

// ---- sources ---------------------------------------------------------------------------------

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

/// A cosine voltage (the MSL's Sources.CosineVoltage):
/// `offset + V*cos(2*pi*f*(time - startTime) + phase)` from `startTime`, `offset` before.
component CosineVoltage extends OnePort {
    param V = 1 [V] "amplitude of the cosine wave";
    param phase = 0 [rad] "phase of the cosine wave";
    param f = 1 [Hz] "frequency of the cosine wave";
    param offset = 0 [V] "voltage offset";
    param startTime = 0 [s] "time offset";
    v = offset + V*step(time, startTime)*cos(2*pi*f*(time - startTime) + phase);
}

/// An exponentially damped sine voltage (the MSL's Sources.ExpSineVoltage):
/// `offset + V*exp(-(time - startTime)*damping)*sin(2*pi*f*(time - startTime) + phase)` from
/// `startTime`, `offset` before.
component ExpSineVoltage extends OnePort {
    param V = 1 [V] "amplitude of the sine wave";
    param f = 2 [Hz] "frequency of the sine wave";
    param phase = 0 [rad] "phase of the sine wave";
    param damping = 1 [1/s] "damping coefficient of the sine wave";
    param offset = 0 [V] "voltage offset";
    param startTime = 0 [s] "time offset";
    v = offset + V*step(time, startTime)*exp(-max(time - startTime, 0)*damping)
                 *sin(2*pi*f*(time - startTime) + phase);
}

/// A trapezoidal voltage (the MSL's Sources.TrapezoidVoltage): from `startTime`, in each
/// `period` it rises from `offset` by `V` during `rising`, holds for `width`, falls during
/// `falling`, and stays at `offset` for the rest; `nperiod` periods (< 0: for ever).
component TrapezoidVoltage extends OnePort {
    param V = 1 [V] "amplitude of the trapezoid";
    param rising = 0 [s] "rising duration of the trapezoid";
    param width = 0.5 [s] "width duration of the trapezoid";
    param falling = 0 [s] "falling duration of the trapezoid";
    param period = 1 [s] "time for one period";
    param Integer nperiod = -1 "number of periods (< 0 means infinite number of periods)";
    param offset = 0 [V] "voltage offset";
    param startTime = 0 [s] "time offset";
    v = offset + (if nperiod < 0 or time < startTime + nperiod*period
                  then V*trapezoid(time, startTime, rising, width, falling, period) else 0);
}

/// A saw tooth voltage (the MSL's Sources.SawToothVoltage): from `offset` up by `V` in each
/// `period` from `startTime`, `offset` before; `nperiod` periods (< 0: for ever).
component SawToothVoltage extends OnePort {
    param V = 1 [V] "amplitude of the saw tooth";
    param period = 1 [s] "time for one period";
    param Integer nperiod = -1 "number of periods (< 0 means infinite number of periods)";
    param offset = 0 [V] "voltage offset";
    param startTime = 0 [s] "time offset";
    v = offset + (if nperiod < 0 or time < startTime + nperiod*period
                  then V*sawtooth(time, period, startTime) else 0);
}

/// A rising and falling exponential voltage (the MSL's Sources.ExponentialsVoltage): from
/// `startTime` it rises as `vMax*(1 - exp(-t/riseTimeConst))` during `riseTime`, then decays
/// from there with `fallTimeConst`; `offset` added, `offset` before.
component ExponentialsVoltage extends OnePort {
    param vMax = 1 [V] "upper bound of the rising edge";
    param riseTime = 0.5 [s] "rise time";
    param riseTimeConst = 0.1 [s] "rise time constant";
    param fallTimeConst = riseTimeConst [s] "fall time constant";
    param offset = 0 [V] "voltage offset";
    param startTime = 0 [s] "time offset";
    v = offset + (if time < startTime then 0
                  else if time < startTime + riseTime
                  then vMax*(1 - exp(-(time - startTime)/riseTimeConst))
                  else vMax*(1 - exp(-riseTime/riseTimeConst))
                       *exp(-max(time - startTime - riseTime, 0)/fallTimeConst));
}

/// A voltage source driven by a signal: `v` is its input.
component SignalVoltage extends OnePort {
}

/// A voltage ramp: `offset` before `startTime`, rising by `V` during `duration`, then held.
component RampVoltage extends OnePort {
    param V = 1 [V] "height of the ramp";
    param duration = 2 [s] "duration of the ramp";
    param offset = 0 [V] "voltage before the ramp";
    param startTime = 0 [s] "start of the ramp";
    v = offset + V*ramp(time, startTime, startTime + duration);
}

/// A pulse voltage (the MSL's Sources.PulseVoltage): `offset + V` for `width` percent of every
/// `period` from `startTime`, else `offset`.
component PulseVoltage extends OnePort {
    param V = 1 [V] "amplitude of the pulse";
    param width = 50 [1] "width of the pulse in % of the period";
    param period = 1 [s] "time for one period";
    param offset = 0 [V] "voltage offset";
    param startTime = 0 [s] "time offset";
    v = offset + V*pulse(time, period*width/100, period, startTime);
}

/// A voltage through a table of `n` points in time, linear between them and held outside
/// (each point a corner the integrator steps onto).
component TableVoltage extends OnePort {
    const npoints = 2 "number of points";
    param times[npoints] = [0, 1] [s] "times of the points, increasing";
    param values[npoints] = [0, 1] [V] "voltages at the points";
    v = interp(time, times, values);
}

/// A sine voltage whose amplitude and frequency are inputs (the MSL's
/// Sources.SineVoltageVariableFrequencyAndAmplitude): `der(phi) = 2*pi*f`,
/// `v = offset + V*sin(phi)`; with `useConstantAmplitude` (`useConstantFrequency`) the input
/// `V` (`f`) is held at `constantAmplitude` (`constantFrequency`) and is left unconnected.
component SineVoltageVariableFrequencyAndAmplitude extends OnePort {
    const Boolean useConstantAmplitude = false "enable constant amplitude";
    param constantAmplitude = 1 [V] "constant amplitude";
    const Boolean useConstantFrequency = false "enable constant frequency";
    param constantFrequency = 1 [Hz] "constant frequency";
    param offset = 0 [V] "offset of the sine wave";
    const nConstantAmplitude = (if useConstantAmplitude then 1 else 0);
    const nConstantFrequency = (if useConstantFrequency then 1 else 0);
    var phi [rad] "phase of the sine wave", V [V] "amplitude (the input)",
        f [Hz] "frequency (the input)";
    init phi = 0;
    for k in 1:nConstantAmplitude { V = constantAmplitude; }
    for k in 1:nConstantFrequency { f = constantFrequency; }
    der(phi) = 2*pi*f;
    v = offset + V*sin(phi);
}

/// A cosine voltage whose amplitude and frequency are inputs (the MSL's
/// Sources.CosineVoltageVariableFrequencyAndAmplitude): `der(phi) = 2*pi*f`,
/// `v = offset + V*cos(phi)`; the constants as in SineVoltageVariableFrequencyAndAmplitude.
component CosineVoltageVariableFrequencyAndAmplitude extends OnePort {
    const Boolean useConstantAmplitude = false "enable constant amplitude";
    param constantAmplitude = 1 [V] "constant amplitude";
    const Boolean useConstantFrequency = false "enable constant frequency";
    param constantFrequency = 1 [Hz] "constant frequency";
    param offset = 0 [V] "offset of the cosine wave";
    const nConstantAmplitude = (if useConstantAmplitude then 1 else 0);
    const nConstantFrequency = (if useConstantFrequency then 1 else 0);
    var phi [rad] "phase of the cosine wave", V [V] "amplitude (the input)",
        f [Hz] "frequency (the input)";
    init phi = 0;
    for k in 1:nConstantAmplitude { V = constantAmplitude; }
    for k in 1:nConstantFrequency { f = constantFrequency; }
    der(phi) = 2*pi*f;
    v = offset + V*cos(phi);
}

/// A current source: the current `I` flows through it from p to n.
component ConstantCurrent extends OnePort {
    param I = 1 [A] "current";
    i = I;
}

/// A current source driven by a signal: `i` is its input.
component SignalCurrent extends OnePort {
}

/// A current step: `offset` before `startTime`, `offset + I` from then on.
component StepCurrent extends OnePort {
    param I = 1 [A] "height of the step";
    param offset = 0 [A] "current before the step";
    param startTime = 0 [s] "time of the step";
    i = offset + I*step(time, startTime);
}

/// A current ramp (the MSL's Sources.RampCurrent): `offset` before `startTime`, rising by `I`
/// during `duration`, then held.
component RampCurrent extends OnePort {
    param I = 1 [A] "height of the ramp";
    param duration = 2 [s] "duration of the ramp";
    param offset = 0 [A] "current offset";
    param startTime = 0 [s] "time offset";
    i = offset + I*ramp(time, startTime, startTime + duration);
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

/// A cosine current (the MSL's Sources.CosineCurrent):
/// `offset + I*cos(2*pi*f*(time - startTime) + phase)` from `startTime`, `offset` before.
component CosineCurrent extends OnePort {
    param I = 1 [A] "amplitude of the cosine wave";
    param phase = 0 [rad] "phase of the cosine wave";
    param f = 1 [Hz] "frequency of the cosine wave";
    param offset = 0 [A] "current offset";
    param startTime = 0 [s] "time offset";
    i = offset + I*step(time, startTime)*cos(2*pi*f*(time - startTime) + phase);
}

/// An exponentially damped sine current (the MSL's Sources.ExpSineCurrent):
/// `offset + I*exp(-(time - startTime)*damping)*sin(2*pi*f*(time - startTime) + phase)` from
/// `startTime`, `offset` before.
component ExpSineCurrent extends OnePort {
    param I = 1 [A] "amplitude of the sine wave";
    param f = 2 [Hz] "frequency of the sine wave";
    param phase = 0 [rad] "phase of the sine wave";
    param damping = 1 [1/s] "damping coefficient of the sine wave";
    param offset = 0 [A] "current offset";
    param startTime = 0 [s] "time offset";
    i = offset + I*step(time, startTime)*exp(-max(time - startTime, 0)*damping)
                 *sin(2*pi*f*(time - startTime) + phase);
}

/// A pulse current (the MSL's Sources.PulseCurrent): `offset + I` for `width` percent of every
/// `period` from `startTime`, else `offset`; `nperiod` periods (< 0: for ever).
component PulseCurrent extends OnePort {
    param I = 1 [A] "amplitude of the pulse";
    param width = 50 [1] "width of the pulse in % of the period";
    param period = 1 [s] "time for one period";
    param Integer nperiod = -1 "number of periods (< 0 means infinite number of periods)";
    param offset = 0 [A] "current offset";
    param startTime = 0 [s] "time offset";
    i = offset + (if nperiod < 0 or time < startTime + nperiod*period
                  then I*pulse(time, period*width/100, period, startTime) else 0);
}

/// A trapezoidal current (the MSL's Sources.TrapezoidCurrent): from `startTime`, in each
/// `period` it rises from `offset` by `I` during `rising`, holds for `width`, falls during
/// `falling`, and stays at `offset` for the rest; `nperiod` periods (< 0: for ever).
component TrapezoidCurrent extends OnePort {
    param I = 1 [A] "amplitude of the trapezoid";
    param rising = 0 [s] "rising duration of the trapezoid";
    param width = 0.5 [s] "width duration of the trapezoid";
    param falling = 0 [s] "falling duration of the trapezoid";
    param period = 1 [s] "time for one period";
    param Integer nperiod = -1 "number of periods (< 0 means infinite number of periods)";
    param offset = 0 [A] "current offset";
    param startTime = 0 [s] "time offset";
    i = offset + (if nperiod < 0 or time < startTime + nperiod*period
                  then I*trapezoid(time, startTime, rising, width, falling, period) else 0);
}

/// A saw tooth current (the MSL's Sources.SawToothCurrent): from `offset` up by `I` in each
/// `period` from `startTime`, `offset` before; `nperiod` periods (< 0: for ever).
component SawToothCurrent extends OnePort {
    param I = 1 [A] "amplitude of the saw tooth";
    param period = 1 [s] "time for one period";
    param Integer nperiod = -1 "number of periods (< 0 means infinite number of periods)";
    param offset = 0 [A] "current offset";
    param startTime = 0 [s] "time offset";
    i = offset + (if nperiod < 0 or time < startTime + nperiod*period
                  then I*sawtooth(time, period, startTime) else 0);
}

/// A rising and falling exponential current (the MSL's Sources.ExponentialsCurrent): from
/// `startTime` it rises as `iMax*(1 - exp(-t/riseTimeConst))` during `riseTime`, then decays
/// from there with `fallTimeConst`; `offset` added, `offset` before.
component ExponentialsCurrent extends OnePort {
    param iMax = 1 [A] "upper bound of the rising edge";
    param riseTime = 0.5 [s] "rise time";
    param riseTimeConst = 0.1 [s] "rise time constant";
    param fallTimeConst = riseTimeConst [s] "fall time constant";
    param offset = 0 [A] "current offset";
    param startTime = 0 [s] "time offset";
    i = offset + (if time < startTime then 0
                  else if time < startTime + riseTime
                  then iMax*(1 - exp(-(time - startTime)/riseTimeConst))
                  else iMax*(1 - exp(-riseTime/riseTimeConst))
                       *exp(-max(time - startTime - riseTime, 0)/fallTimeConst));
}

/// A current through a table of `n` points in time, linear between them and held outside.
component TableCurrent extends OnePort {
    const npoints = 2 "number of points";
    param times[npoints] = [0, 1] [s] "times of the points, increasing";
    param values[npoints] = [0, 1] [A] "currents at the points";
    i = interp(time, times, values);
}

/// A sine current whose amplitude and frequency are inputs (the MSL's
/// Sources.SineCurrentVariableFrequencyAndAmplitude): `der(phi) = 2*pi*f`,
/// `i = offset + I*sin(phi)`; with `useConstantAmplitude` (`useConstantFrequency`) the input
/// `I` (`f`) is held at `constantAmplitude` (`constantFrequency`) and is left unconnected.
component SineCurrentVariableFrequencyAndAmplitude extends OnePort {
    const Boolean useConstantAmplitude = false "enable constant amplitude";
    param constantAmplitude = 1 [A] "constant amplitude";
    const Boolean useConstantFrequency = false "enable constant frequency";
    param constantFrequency = 1 [Hz] "constant frequency";
    param offset = 0 [A] "offset of the sine wave";
    const nConstantAmplitude = (if useConstantAmplitude then 1 else 0);
    const nConstantFrequency = (if useConstantFrequency then 1 else 0);
    var phi [rad] "phase of the sine wave", I [A] "amplitude (the input)",
        f [Hz] "frequency (the input)";
    init phi = 0;
    for k in 1:nConstantAmplitude { I = constantAmplitude; }
    for k in 1:nConstantFrequency { f = constantFrequency; }
    der(phi) = 2*pi*f;
    i = offset + I*sin(phi);
}

/// A cosine current whose amplitude and frequency are inputs (the MSL's
/// Sources.CosineCurrentVariableFrequencyAndAmplitude): `der(phi) = 2*pi*f`,
/// `i = offset + I*cos(phi)`; the constants as in SineCurrentVariableFrequencyAndAmplitude.
component CosineCurrentVariableFrequencyAndAmplitude extends OnePort {
    const Boolean useConstantAmplitude = false "enable constant amplitude";
    param constantAmplitude = 1 [A] "constant amplitude";
    const Boolean useConstantFrequency = false "enable constant frequency";
    param constantFrequency = 1 [Hz] "constant frequency";
    param offset = 0 [A] "offset of the cosine wave";
    const nConstantAmplitude = (if useConstantAmplitude then 1 else 0);
    const nConstantFrequency = (if useConstantFrequency then 1 else 0);
    var phi [rad] "phase of the cosine wave", I [A] "amplitude (the input)",
        f [Hz] "frequency (the input)";
    init phi = 0;
    for k in 1:nConstantAmplitude { I = constantAmplitude; }
    for k in 1:nConstantFrequency { f = constantFrequency; }
    der(phi) = 2*pi*f;
    i = offset + I*cos(phi);
}

// ---- sensors ---------------------------------------------------------------------------------

/// A voltmeter: the voltage `v` between its pins, no current.
component VoltageSensor extends OnePort {
    i = 0;
}

/// An ammeter: the current `i` through it, no voltage drop.
component CurrentSensor extends OnePort {
    v = 0;
}

/// A potential sensor (the MSL's Sensors.PotentialSensor): the potential `phi` of its pin, no
/// current.
component PotentialSensor {
    var phi [V] "absolute potential (the output)", i [A] "current into the pin";
    pole p = (phi, flow i) at left;
    i = 0;
}

/// A power sensor (the MSL's Sensors.PowerSensor): the current path pc--nc without a voltage
/// drop, the voltage path pv--nv without a current, `power` = the voltage between pv and nv
/// times the current from pc to nc.
component PowerSensor {
    var power [W] "instantaneous power (the output)", v [V] "voltage pv - nv",
        i [A] "current from pc to nc", v_pc [V], i_pc [A], v_nc [V], i_nc [A], v_pv [V],
        i_pv [A], v_nv [V], i_nv [A];
    pole pc = (v_pc, flow i_pc) at left;
    pole nc = (v_nc, flow i_nc) at right;
    pole pv = (v_pv, flow i_pv) at top;
    pole nv = (v_nv, flow i_nv) at bottom;
    v_pc = v_nc;
    i_pc + i_nc = 0;
    i = i_pc;
    i_pv = 0;
    i_nv = 0;
    v = v_pv - v_nv;
    power = v*i;
}
