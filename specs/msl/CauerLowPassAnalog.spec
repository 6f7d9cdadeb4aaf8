import electrical;

/// Modelica.Electrical.Analog.Examples.CauerLowPassAnalog: a fifth-order Cauer low-pass filter
/// of capacitors and inductors, its step response. Written as the Modelica original: C1, C2, C3
/// (and C3, C4, C5) form loops of capacitors, and the planner reduces the index.
component CauerLowPassAnalog {
    param l1 = 1.304 [H];
    param l2 = 0.8586 [H];
    param c1 = 1.072 [F];
    param c2 = 1/(1.704992^2*l1) [F];
    param c3 = 1.682 [F];
    param c4 = 1/(1.179945^2*l2) [F];
    param c5 = 0.7262 [F];
    electrical.Ground G;
    electrical.Capacitor C1(C = c1);
    electrical.Capacitor C2(C = c2);
    electrical.Capacitor C3(C = c3);
    electrical.Capacitor C4(C = c4);
    electrical.Capacitor C5(C = c5);
    electrical.Inductor L1(L = l1);
    electrical.Inductor L2(L = l2);
    electrical.Resistor R1(R = 1);
    electrical.Resistor R2(R = 1);
    electrical.StepVoltage V(startTime = 1, offset = 0, V = 1);
    connect(V.p, R1.p);
    connect(R1.n, C1.p, L1.p, C2.p);
    connect(L1.n, C2.n, C3.p, C4.p, L2.p);
    connect(L2.n, C4.n, C5.p, R2.p);
    connect(C1.n, G.p, C3.n, C5.n, R2.n, V.n);
    init C1.v = 0;
    init C3.v = 0;
    init C5.v = 0;
    init L1.i = 0;
    init L2.i = 0;
    simulate {
        start = 0;
        stop = 60;
        output = 0.012;
        rtol = 1e-6;
        record = (C1.v, C3.v, C5.v, L1.i, L2.i);
    }
}
