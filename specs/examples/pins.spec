// Two-pin electrical elements for the examples of connections (`connect`, `flow`).

package pins;

/// A resistor: `v_p - v_n = R*i`; the current `i` enters at `p` and leaves at `n`.
component Resistor {
    param R = 1 [Ohm] "resistance";
    var v_p [V] "potential at p", v_n [V] "potential at n",
        i [A] "current into p", i_n [A] "current into n";
    pole p = (v_p, flow i);
    pole n = (v_n, flow i_n);
    i + i_n = 0;
    v_p - v_n = R*i;
}

/// A capacitor: `C*der(v) = i` with `v = v_p - v_n`.
component Capacitor {
    param C = 1e-3 [F] "capacitance";
    var v [V] "voltage", v_p [V], v_n [V], i [A], i_n [A];
    pole p = (v_p, flow i);
    pole n = (v_n, flow i_n);
    i + i_n = 0;
    v = v_p - v_n;
    C*der(v) = i;
}

/// An ideal voltage source: `v_p - v_n = U`.
component VoltageSource {
    param U = 1 [V] "voltage";
    var v_p [V], v_n [V], i [A], i_n [A];
    pole p = (v_p, flow i);
    pole n = (v_n, flow i_n);
    i + i_n = 0;
    v_p - v_n = U;
}

/// The reference potential.
component Ground {
    var v [V], i [A];
    pole p = (v, flow i);
    v = 0;
}
