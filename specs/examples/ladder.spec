import "pins.spec";

/// A ladder of N RC sections, each a resistor in series and a capacitor to ground, built with
/// arrays of instances and `for`; a subcircuit with poles of its own connects inside.
component Section {
    param R = 1 [Ohm];
    param C = 1e-3 [F];
    var v_in [V], v_out [V], i_in [A], i_out [A], v_gnd [V], i_gnd [A];
    pole a = (v_in, flow i_in);
    pole b = (v_out, flow i_out);
    pole g = (v_gnd, flow i_gnd);
    pins.Resistor r(R = R);
    pins.Capacitor c(C = C);
    connect(a, r.p);                  // an own pole: its flow enters from outside
    connect(r.n, c.p, b);
    connect(c.n, g);
}

component Ladder {
    const N = 4;
    param U = 1 [V];
    param R[N] = [1, 2, 3, 4] [Ohm];
    VoltageSource source(U = U);
    Ground ground;
    Section s[N](R = R, C = 1e-3);    // R element by element, C the same for every section
    connect(source.p, s[1].a);
    for k in 1:N - 1 { connect(s[k].b, s[k + 1].a); }
    connect(source.n, ground.p);
    for k in 1:N { connect(s[k].g, ground.p); }
    var total [V] "the sum of the capacitor voltages";
    total = sum(s[k].c.v for k in 1:N);
    simulate {
        stop = 0.1;
        record = (s[1].c.v, s[N].c.v, total);
    }
}
