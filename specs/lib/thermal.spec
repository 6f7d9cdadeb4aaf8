// Lumped heat transfer: ports carry the temperature and, as a flow, the heat flow rate that
// enters the component there.

package thermal;

/// A lumped thermal capacity: `C*der(T) = Q`.
component HeatCapacitor {
    param C = 1 [J/K] "heat capacity";
    var T [K] "temperature", Q [W] "heat flow rate into the capacitor";
    pole port = (T, flow Q);
    C*der(T) = Q;
}

/// Heat conduction between two ports: `Q = G*dT`.
component ThermalConductor {
    param G = 1 [W/K] "thermal conductance";
    var T_a [K], Q_a [W], T_b [K], Q_b [W], dT [K] "T_a - T_b", Q [W] "from a to b";
    pole port_a = (T_a, flow Q_a);
    pole port_b = (T_b, flow Q_b);
    dT = T_a - T_b;
    Q = Q_a;
    Q_a + Q_b = 0;
    Q = G*dT;
}

/// A port held at the temperature `T`.
component FixedTemperature {
    param T = 293.15 [K] "temperature of the port";
    var T_port [K], Q [W];
    pole port = (T_port, flow Q);
    T_port = T;
}
