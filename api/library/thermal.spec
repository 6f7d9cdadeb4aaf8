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

/// Convection between a solid's port and a fluid's: `Q = Gc*(T_solid - T_fluid)`, the
/// convective conductance `Gc` (the heat transfer coefficient times the area).
component Convection {
    param Gc = 1 [W/K] "convective thermal conductance";
    var T_s [K] "temperature of the solid", Q_s [W], T_f [K] "temperature of the fluid", Q_f [W],
        Q [W] "heat flow from the solid to the fluid";
    pole solid = (T_s, flow Q_s);
    pole fluid = (T_f, flow Q_f);
    Q = Q_s;
    Q_s + Q_f = 0;
    Q = Gc*(T_s - T_f);
}

/// A constant heat flow `Q_flow` into the port.
component FixedHeatFlow {
    param Q_flow = 1 [W] "heat flow into the port";
    var T [K], Q [W];
    pole port = (T, flow Q);
    Q = -Q_flow;
}

/// A heat flow into the port given by a signal: `Q_flow` is its input.
component PrescribedHeatFlow {
    var Q_flow [W] "heat flow into the port, the input", T [K], Q [W];
    pole port = (T, flow Q);
    Q = -Q_flow;
}

/// A thermometer: the temperature of the port, no heat flow.
component TemperatureSensor {
    var T [K] "temperature, the output", Q [W];
    pole port = (T, flow Q);
    Q = 0;
}
