import electrical;
import thermal;

/// Semiconductor and resistive elements on a voltage ramp: an exponential diode (continued
/// linearly above Maxexp), a Zener diode through its three areas, a temperature-dependent
/// diode and a resistor whose heat ports sit at 350 K, and a conductor charging a capacitor.
component Diodes {
    electrical.RampVoltage ramp(V = 1.2, duration = 1, offset = -0.6);
    electrical.RampVoltage zramp(V = 7, duration = 1, offset = -6);
    electrical.Diode diode;
    electrical.Diode hot(useTemperatureDependency = true, Ids = 1e-9, N = 1.5);
    electrical.ZDiode zener;
    electrical.Resistor heated(R = 10, T_ref = 300, alpha = 0.004, useHeatPort = true);
    electrical.Conductor conductor(G = 0.5, T = 320, T_ref = 300, alpha = 0.01);
    electrical.ConstantVoltage u(V = 2);
    electrical.Capacitor c(C = 1);
    thermal.FixedTemperature ambient(T = 350);
    electrical.Ground g;
    connect(ramp.p, diode.p, hot.p);
    connect(zramp.p, zener.p);
    connect(u.p, heated.p, conductor.p);
    connect(conductor.n, c.p);
    connect(g.p, ramp.n, zramp.n, u.n, diode.n, hot.n, zener.n, heated.n, c.n);
    init c.v = 0;
    connect(hot.heatPort, heated.heatPort, ambient.port);
    simulate {
        stop = 1;
        output = 0.002;
        record = (diode.v, diode.i, hot.i, zener.v, zener.i, heated.i, heated.LossPower,
                  ambient.Q, conductor.i);
    }
}
