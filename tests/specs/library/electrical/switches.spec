import electrical;

/// Switches: a two-way switch moving 10 V from 10 Ohm (n1) to 5 Ohm (n2) at 0.1 s, its MSL 3.2
/// name the other way round; a closer and an opener with arcs interrupting 50 V into 0.1 H and
/// 1 Ohm at 0.5 s: the arc's voltage rises from 30 V at 10 kV/s to 60 V until the current
/// has fallen to zero.
component Switches {
    electrical.ConstantVoltage source(V = 10);
    electrical.IdealTwoWaySwitch twoWay;
    electrical.IdealCommutingSwitch commuting;
    electrical.Resistor r1(R = 10);
    electrical.Resistor r2(R = 5);
    electrical.Resistor r3(R = 10);
    electrical.Resistor r4(R = 5);
    electrical.ConstantVoltage supply(V = 50);
    electrical.CloserWithArc closer(V0 = 30, dVdt = 10e3, Vmax = 60);
    electrical.OpenerWithArc opener(V0 = 30, dVdt = 10e3, Vmax = 60);
    electrical.Inductor l1(L = 0.1);
    electrical.Inductor l2(L = 0.1);
    electrical.Resistor load1(R = 1);
    electrical.Resistor load2(R = 1);
    electrical.Ground g;
    connect(source.p, twoWay.p, commuting.p);
    connect(twoWay.n1, r1.p);
    connect(twoWay.n2, r2.p);
    connect(commuting.n1, r3.p);
    connect(commuting.n2, r4.p);
    connect(supply.p, closer.p, opener.p);
    connect(closer.n, l1.p);
    connect(opener.n, l2.p);
    connect(l1.n, load1.p);
    connect(l2.n, load2.p);
    connect(g.p, source.n, r1.n, r2.n, r3.n, r4.n, supply.n, load1.n, load2.n);
    twoWay.control = time >= 0.1;
    commuting.control = time < 0.1;
    closer.control = time < 0.5;
    opener.control = time >= 0.5;
    init l1.i = 0;
    init l2.i = 0;
    simulate {
        stop = 0.7;
        output = 5e-4;
        record = (r1.i, r2.i, r3.i, r4.i, closer.i, closer.v, opener.i, opener.v,
                  closer.quenched, closer.tSwitch);
    }
}
