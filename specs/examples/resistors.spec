// Resistors in series: the same spec computes the current from the voltages, or a voltage
// from the current, as the goal asks.

/// An ohmic resistor between two electric poles.
component Resistor {
    param R = 100 [Ohm] "resistance";
    var u_in [V], u_out [V], i [A];
    pole a = (u_in, i);
    pole b = (u_out, i);
    u_in - u_out = R*i;
}

/// Two resistors in series, connected pole to pole.
component Series {
    param R1 = 100 [Ohm];
    param R2 = 300 [Ohm];
    Resistor r1(R = R1);
    Resistor r2(R = R2);
    var u_in [V], u_out [V], i [A];
    u_in = r1.u_in;
    r1.b = r2.a;
    u_out = r2.u_out;
    i = r1.i;

    goal u_in, u_out -> i;
    goal u_in, i -> u_out;
}
