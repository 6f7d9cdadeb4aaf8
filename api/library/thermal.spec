// Lumped heat transfer: ports carry the temperature and, as a flow, the heat flow rate that
// enters the component there.

package thermal;

/// A lumped thermal capacity: `C*der(T) = Q`.
component HeatCapacitor {
    param C = 1 [J/K] "heat capacity";
    var T [K] "temperature", Q [W] "heat flow rate into the capacitor";
    pole port = (T, flow Q) at bottom;
    C*der(T) = Q;
}

/// Heat conduction between two ports: `Q = G*dT`.
component ThermalConductor {
    param G = 1 [W/K] "thermal conductance";
    var T_a [K], Q_a [W], T_b [K], Q_b [W], dT [K] "T_a - T_b", Q [W] "from a to b";
    pole port_a = (T_a, flow Q_a) at left;
    pole port_b = (T_b, flow Q_b) at right;
    dT = T_a - T_b;
    Q = Q_a;
    Q_a + Q_b = 0;
    Q = G*dT;
}

/// A port held at the temperature `T`.
component FixedTemperature {
    param T = 293.15 [K] "temperature of the port";
    var T_port [K], Q [W];
    pole port = (T_port, flow Q) at right;
    T_port = T;
}

/// Convection between a solid's port and a fluid's: `Q = Gc*(T_solid - T_fluid)`, the
/// convective conductance `Gc` (the heat transfer coefficient times the area).
component Convection {
    param Gc = 1 [W/K] "convective thermal conductance";
    var T_s [K] "temperature of the solid", Q_s [W], T_f [K] "temperature of the fluid", Q_f [W],
        Q [W] "heat flow from the solid to the fluid";
    pole solid = (T_s, flow Q_s) at left;
    pole fluid = (T_f, flow Q_f) at right;
    Q = Q_s;
    Q_s + Q_f = 0;
    Q = Gc*(T_s - T_f);
}

/// A constant heat flow `Q_flow` into what the port is connected to, scaled by
/// `1 + alpha*(T - T_ref)` for losses that depend on the temperature.
component FixedHeatFlow {
    param Q_flow = 1 [W] "heat flow into the port";
    param T_ref = 293.15 [K] "reference temperature";
    param alpha = 0 [1/K] "temperature coefficient of the heat flow";
    var T [K], Q [W];
    pole port = (T, flow Q) at right;
    Q = -Q_flow*(1 + alpha*(T - T_ref));
}

/// A heat flow into what the port is connected to given by a signal, `Q_flow` its input, scaled
/// by `1 + alpha*(T - T_ref)` for losses that depend on the temperature.
component PrescribedHeatFlow {
    param T_ref = 293.15 [K] "reference temperature";
    param alpha = 0 [1/K] "temperature coefficient of the heat flow";
    var Q_flow [W] "heat flow into the port, the input", T [K], Q [W];
    pole port = (T, flow Q) at right;
    Q = -Q_flow*(1 + alpha*(T - T_ref));
}

/// A thermometer: the temperature of the port, no heat flow.
component TemperatureSensor {
    var T [K] "temperature, the output", Q [W];
    pole port = (T, flow Q) at left;
    Q = 0;
}

/// Two heat ports and one heat flow between them that nothing stores (Modelica's Element1D):
/// `dT = T_a - T_b`, the heat flow rate `Q_flow` enters at port_a and leaves at port_b.
/// ThermalResistor and BodyRadiation extend it.
component Element1D {
    var T_a [K] "temperature of port_a", Q_a [W] "heat flow into port_a",
        T_b [K] "temperature of port_b", Q_b [W] "heat flow into port_b",
        dT [K] "T_a - T_b", Q_flow [W] "heat flow rate from port_a to port_b";
    pole port_a = (T_a, flow Q_a) at left;
    pole port_b = (T_b, flow Q_b) at right;
    dT = T_a - T_b;
    Q_a = Q_flow;
    Q_b = -Q_flow;
}

/// Heat conduction given by its thermal resistance: `dT = R*Q_flow` (R may be 0, for resistors
/// in series).
component ThermalResistor extends Element1D {
    param R = 1 [K/W] "thermal resistance";
    dT = R*Q_flow;
}

/// Radiation between two bodies: `Q_flow = Gr*sigma*(T_a^4 - T_b^4)`, the net radiation
/// conductance `Gr` (the emission value times the area, for a body in a large room) and the
/// Stefan-Boltzmann constant `sigma`.
component BodyRadiation extends Element1D {
    param Gr = 1 [m^2] "net radiation conductance between the two surfaces";
    const sigma = 5.670374419e-8 [W/(m^2*K^4)] "the Stefan-Boltzmann constant";
    Q_flow = Gr*sigma*(T_a^4 - T_b^4);
}

/// Collects the heat flows of up to six ports into one (Modelica's ThermalCollector, its `m`
/// ports here port_a1 ... port_a6, since a pole cannot be an array): every port at the
/// temperature of port_b, `Q_b + sum(Q_a) = 0`. An unconnected port carries no heat.
component ThermalCollector {
    var T_a1 [K], Q_a1 [W] "heat flow into port_a1", T_a2 [K], Q_a2 [W] "heat flow into port_a2",
        T_a3 [K], Q_a3 [W] "heat flow into port_a3", T_a4 [K], Q_a4 [W] "heat flow into port_a4",
        T_a5 [K], Q_a5 [W] "heat flow into port_a5", T_a6 [K], Q_a6 [W] "heat flow into port_a6",
        T_b [K] "temperature of port_b", Q_b [W] "heat flow into port_b";
    pole port_a1 = (T_a1, flow Q_a1);
    pole port_a2 = (T_a2, flow Q_a2);
    pole port_a3 = (T_a3, flow Q_a3);
    pole port_a4 = (T_a4, flow Q_a4);
    pole port_a5 = (T_a5, flow Q_a5);
    pole port_a6 = (T_a6, flow Q_a6);
    pole port_b = (T_b, flow Q_b) at right;
    Q_b + Q_a1 + Q_a2 + Q_a3 + Q_a4 + Q_a5 + Q_a6 = 0;
    T_a1 = T_b;
    T_a2 = T_b;
    T_a3 = T_b;
    T_a4 = T_b;
    T_a5 = T_b;
    T_a6 = T_b;
}

/// A port held at the temperature `T` given by a signal: `T` is its input; the port takes
/// whatever heat keeps it there.
component PrescribedTemperature {
    var T [K] "temperature of the port, the input", T_port [K], Q [W] "heat flow into the port";
    pole port = (T_port, flow Q) at right;
    T_port = T;
}

/// A relative thermometer: `T_rel = T_a - T_b`, no heat flow at either port.
component RelTemperatureSensor {
    var T_rel [K] "temperature difference port_a - port_b, the output", T_a [K], Q_a [W],
        T_b [K], Q_b [W];
    pole port_a = (T_a, flow Q_a) at left;
    pole port_b = (T_b, flow Q_b) at right;
    T_rel = T_a - T_b;
    Q_a = 0;
    Q_b = 0;
}

/// A heat flow meter: the heat flow rate `Q_flow` from port_a to port_b passes it, with no
/// temperature drop.
component HeatFlowSensor {
    var Q_flow [W] "heat flow rate from port_a to port_b, the output", T_a [K], Q_a [W],
        T_b [K], Q_b [W];
    pole port_a = (T_a, flow Q_a) at left;
    pole port_b = (T_b, flow Q_b) at right;
    T_a = T_b;
    Q_a + Q_b = 0;
    Q_flow = Q_a;
}
