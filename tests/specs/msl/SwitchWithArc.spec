import electrical;

/// Modelica.Blocks.Sources.BooleanPulse: true for `width` percent of each `period` from
/// `startTime`, else false (1 and 0 here).
component BooleanPulse {
    param width = 50 "width of a pulse, percent of the period";
    param period = 1 [s] "time of one period";
    param startTime = 0 [s] "time of the first pulse";
    var y [1] "the pulse, 1 (true) or 0 (false)";
    y = pulse(time, period*width/100, period, startTime);
}

/// Modelica.Electrical.Analog.Interfaces.IdealSwitchWithArc: closed, `v = Ron*i`; from the
/// instant `off` turns true an arc holds `v = min(Vmax, V0 + dVdt*(time - tSwitch))*sign(i)`
/// until the current has fallen to `|i| <= |v|*Goff` (quenched), then `i = Goff*v`.
/// The MSL's `quenched = off and (|i| <= |v|*Goff or pre(quenched))`, with `pre(quenched)`
/// true at the start, is `off and (q or tSwitch = -inf)`: the discrete `q` is set where the
/// quench condition turns true while off (after the switch-off instant has been taken) and
/// cleared where `off` turns false; a switch that starts off has never switched off
/// (`tSwitch` still -inf) and is quenched, as `pre(quenched) = true` makes it there.
component IdealSwitchWithArc extends OnePort {
    param Ron = 1e-5 [Ohm] "closed switch resistance";
    param Goff = 1e-5 [S] "opened switch conductance";
    param V0 = 30 [V] "initial arc voltage";
    param dVdt = 10e3 [V/s] "arc voltage slope";
    param Vmax = 60 [V] "maximum arc voltage";
    const tNever = -1e300 [s] "-inf: the start value of tSwitch";
    var off [1] "1: off-state (but maybe not quenched), 0: on (the input of the switch)";
    discrete q = 0 [1] "1 once the arc has quenched since the last switch-off";
    discrete tSwitch = tNever [s] "last switch-off instant";
    when off > 0.5 { tSwitch := time; }
    when off > 0.5 and tSwitch > tNever and q < 0.5 and abs(i) <= abs(v)*Goff { q := 1; }
    when off < 0.5 { q := 0; }
    v = (if off > 0.5 then
             (if q > 0.5 or tSwitch <= tNever then i/Goff
              else min(Vmax, V0 + dVdt*(time - tSwitch))*sign(i))
         else Ron*i);
}

/// Modelica.Electrical.Analog.Ideal.CloserWithArc: `off = not control`.
component CloserWithArc extends IdealSwitchWithArc {
    var control [1] "1 (true): p--n connected, 0 (false): switch open";
    off = 1 - control;
}

/// Modelica.Electrical.Analog.Ideal.OpenerWithArc: `off = control`.
component OpenerWithArc extends IdealSwitchWithArc {
    var control [1] "0 (false): p--n connected, 1 (true): switch open";
    off = control;
}

/// Modelica.Electrical.Analog.Examples.SwitchWithArc: two 50 V circuits with an R-L load
/// switched by a 1 s Boolean pulse, one through an ideal closing switch, one through a
/// closing switch with an arc (V0 = 30 V rising at 10 kV/s to 60 V) that keeps the current
/// flowing after opening until it is quenched.
component SwitchWithArc {
    BooleanPulse booleanPulse(period = 1);
    electrical.Ground ground1;
    electrical.ConstantVoltage constantVoltage1(V = 50);
    electrical.Inductor inductor1(L = 0.1);
    electrical.Resistor resistor1(R = 1);
    electrical.IdealClosingSwitch switch1;
    electrical.Ground ground2;
    electrical.ConstantVoltage constantVoltage2(V = 50);
    electrical.Inductor inductor2(L = 0.1);
    electrical.Resistor resistor2(R = 1);
    CloserWithArc switch2(dVdt = 10000, V0 = 30, Vmax = 60);
    connect(inductor1.n, resistor1.p);
    connect(resistor1.n, ground1.p);
    connect(constantVoltage1.n, ground1.p);
    connect(switch1.n, inductor1.p);
    connect(constantVoltage1.p, switch1.p);
    connect(inductor2.n, resistor2.p);
    connect(resistor2.n, ground2.p);
    connect(constantVoltage2.n, ground2.p);
    connect(switch2.n, inductor2.p);
    connect(constantVoltage2.p, switch2.p);
    switch1.control = booleanPulse.y > 0.5;
    switch2.control = booleanPulse.y;
    init inductor1.i = 0;
    init inductor2.i = 0;
    simulate {
        start = 0;
        stop = 2;
        output = 0.00025;
        rtol = 1e-6;
        record = (switch1.i, switch2.i, switch1.v, switch2.v);
    }
}
