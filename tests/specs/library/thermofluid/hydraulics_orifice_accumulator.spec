import hydraulics;

/// A volume discharges through an orifice into the tank, turbulent and then laminar near zero;
/// a flow source charges an empty accumulator through its precharge pressure, and another,
/// isothermal and charged at the start, gives oil to a flow drawn from it.
component OrificeAccumulator {
    hydraulics.Volume volume(V = 1e-3, B = 1.4e9, p_start = 1e7);
    hydraulics.Orifice orifice(Cd = 0.61, A = 1e-7, rho = 853, dp_tr = 1e4);
    hydraulics.Tank tank;
    connect(volume.port, orifice.a);
    connect(orifice.b, tank.port);

    hydraulics.FlowSource charge(Q = 1e-4);
    hydraulics.Accumulator accumulator(V0 = 1e-3, p0 = 5e6, n = 1.4);
    connect(charge.port, accumulator.port);

    hydraulics.FlowSource draw(Q = -5e-5);
    hydraulics.Accumulator charged(V0 = 2e-3, p0 = 4e6, n = 1, p_start = 8e6);
    connect(draw.port, charged.port);

    simulate {
        stop = 2;
        output = 0.001;
        record = (volume.p, orifice.q, orifice.dp, accumulator.p, accumulator.V, accumulator.V_gas,
                  charged.p, charged.V, charged.V_gas);
    }
}
