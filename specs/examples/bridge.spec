import "pins.spec";

/// A resistor network solved by hand: 10 V over R1 = 1 Ohm in series with R2 = R3 = 2 Ohm in
/// parallel (1 Ohm), so 5 A flow from the source and the middle node is at 5 V.
component Bridge {
    pins.VoltageSource source(U = 10);
    Resistor r1(R = 1);
    Resistor r2(R = 2);
    Resistor r3(R = 2);
    Ground ground;
    var i [A] "current from the source", v_mid [V] "potential of the middle node";
    i = r1.i;
    v_mid = r2.v_p;
    connect(source.p, r1.p);
    connect(r1.n, r2.p, r3.p);        // a node of three pins: one connection set
    connect(r2.n, r3.n);
    connect(r3.n, source.n, ground.p); // shares r3.n with the set above: they merge
    goal -> i, v_mid;
}
