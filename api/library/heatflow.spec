// Simple thermo-fluid flow (the MSL's Modelica.Thermal.FluidHeatFlow): an incompressible medium
// of constant properties carries heat along with its flow. A flow port carries the pressure p
// [Pa] and the specific enthalpy h [J/kg] and, as flows into the component, the mass flow rate
// m_flow [kg/s] and the enthalpy flow rate H_flow [W] (the MSL's FlowPort):
// `pole flowPort_a = (p_a, flow m_flow_a, h_a, flow H_flow_a)`.
//
// The medium: where the MSL hands a record `medium` to each component, here each component has
// the record's parameters under its names, `rho`, `cp`, `cv`, `lambda`, `nu`, with the MSL's
// defaults (Media.Medium(): all 1). Components connected to one another must be given the same
// values (the MSL asserts it at the connection; here nothing checks it): for water,
// `(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6)`.
//
// The enthalpy a port carries is chosen by the direction of the flow, the MSL's semiLinear:
// `H_flow = if noEvent(m_flow >= 0) then m_flow*h_port else m_flow*h`, what flows in carries
// the port's enthalpy, what flows out the component's own. It is continuous (smooth(0, ...) in
// the MSL), so it needs no event. At zero flow it leaves a port's enthalpy undetermined, as in
// the MSL: a circuit whose flow stops altogether has no temperature at its nodes.

package heatflow;

/// The upstream rule of a flow port (the MSL's `semiLinear(m_flow, h_port, h)`): what flows in
/// carries the port's enthalpy `h_port`, what flows out the component's `h`.
fn semiLinear(m_flow, h_port, h) = if noEvent(m_flow >= 0) then m_flow*h_port else m_flow*h;

/// The flow half of a two-port (the MSL's BaseClasses.TwoPort without its energy balance,
/// which TwoPort and Valve add): the pressure drop `dp = p_a - p_b`, the volume flow
/// `V_flow = m_flow_a/rho` from a to b, the outlet temperature `T` (`h = cp*T`), the ports'
/// enthalpy flows by the direction of the flow, the temperature rise `dT` in the flow's
/// direction and the temperature `T_q` at which heat is exchanged (`tapT` between inlet and
/// outlet, 1: the outlet).
component PartialTwoPort {
    param rho = 1 [kg/m^3] "density of the medium";
    param cp = 1 [J/(kg*K)] "specific heat capacity of the medium at constant pressure";
    param cv = 1 [J/(kg*K)] "specific heat capacity of the medium at constant volume";
    param lambda = 1 [W/(m*K)] "thermal conductivity of the medium";
    param nu = 1 [m^2/s] "kinematic viscosity of the medium";
    param T0 = 293.15 [K] "initial temperature of the medium";
    param tapT = 1 [1] "temperature of the heat exchange between inlet (0) and outlet (1)";
    var p_a [Pa] "pressure at flowPort_a", m_flow_a [kg/s] "mass flow into flowPort_a",
        h_a [J/kg] "specific enthalpy at flowPort_a", H_flow_a [W] "enthalpy flow into flowPort_a",
        p_b [Pa] "pressure at flowPort_b", m_flow_b [kg/s] "mass flow into flowPort_b",
        h_b [J/kg] "specific enthalpy at flowPort_b", H_flow_b [W] "enthalpy flow into flowPort_b",
        dp [Pa] "pressure drop a -> b", V_flow [m^3/s] "volume flow a -> b",
        Q_flow [W] "heat exchanged with the medium", T [K] "outlet temperature of the medium",
        T_a [K] "temperature at flowPort_a", T_b [K] "temperature at flowPort_b",
        dT [K] "temperature rise of the medium in the flow's direction",
        T_q [K] "temperature relevant for the heat exchange",
        h [J/kg] "specific enthalpy of the medium";
    pole flowPort_a = (p_a, flow m_flow_a, h_a, flow H_flow_a) at left;
    pole flowPort_b = (p_b, flow m_flow_b, h_b, flow H_flow_b) at right;
    assert tapT >= 0 and tapT <= 1 "tapT lies between 0 (the inlet) and 1 (the outlet)";
    dp = p_a - p_b;
    V_flow = m_flow_a/rho;
    T_a = h_a/cp;
    T_b = h_b/cp;
    dT = (if noEvent(V_flow >= 0) then T - T_a else T_b - T);
    h = cp*T;
    T_q = T - sign(V_flow)*(1 - tapT)*dT;
    m_flow_a + m_flow_b = 0;
    H_flow_a = semiLinear(m_flow_a, h_a, h);
    H_flow_b = semiLinear(m_flow_b, h_b, h);
    init T = T0;
}

/// A two-port holding the mass `m` of medium (the MSL's BaseClasses.TwoPort): its energy
/// balance `m*cv*der(T) = H_flow_a + H_flow_b + Q_flow`, or without the mass (`m = 0`, a
/// constant decided when compiling) `0 = H_flow_a + H_flow_b + Q_flow`.
component TwoPort extends PartialTwoPort {
    const m = 1 [kg] "mass of medium (0: no heat stored)";
    0 = (if m > 0 then m*cv*der(T) - (H_flow_a + H_flow_b + Q_flow)
         else H_flow_a + H_flow_b + Q_flow);
}

/// An ambient of given pressure and temperature (the MSL's Sources.Ambient): the port at
/// `ambientPressure`; what flows in from it is at `ambientTemperature`, what flows into it mixes
/// into it. Each is an input where `usePressureInput` (`useTemperatureInput`), else the
/// parameter `constantAmbientPressure` (`constantAmbientTemperature`).
component Ambient {
    param rho = 1 [kg/m^3] "density of the medium";
    param cp = 1 [J/(kg*K)] "specific heat capacity of the medium at constant pressure";
    param cv = 1 [J/(kg*K)] "specific heat capacity of the medium at constant volume";
    param lambda = 1 [W/(m*K)] "thermal conductivity of the medium";
    param nu = 1 [m^2/s] "kinematic viscosity of the medium";
    const Boolean usePressureInput = false "= true, if the pressure is an input";
    param constantAmbientPressure = 0 [Pa] "ambient pressure, without the input";
    const Boolean useTemperatureInput = false "= true, if the temperature is an input";
    param constantAmbientTemperature = 293.15 [K] "ambient temperature, without the input";
    var p_port [Pa] "pressure at flowPort", m_flow_port [kg/s] "mass flow into flowPort",
        h_port [J/kg] "specific enthalpy at flowPort", H_flow_port [W] "enthalpy flow into flowPort",
        T_port [K] "temperature at flowPort", T [K] "temperature of the ambient",
        h [J/kg] "specific enthalpy of the ambient",
        ambientPressure [Pa] "the ambient pressure (the input where usePressureInput)",
        ambientTemperature [K] "the ambient temperature (the input where useTemperatureInput)";
    pole flowPort = (p_port, flow m_flow_port, h_port, flow H_flow_port);
    T_port = h_port/cp;
    T = h/cp;
    H_flow_port = semiLinear(m_flow_port, h_port, h);
    0 = if usePressureInput then 0 else ambientPressure - constantAmbientPressure;
    0 = if useTemperatureInput then 0 else ambientTemperature - constantAmbientTemperature;
    p_port = ambientPressure;
    T = ambientTemperature;
}

/// Sets the pressure level `p` of a closed circuit at its port (the MSL's
/// Sources.AbsolutePressure): no enthalpy flows through it.
component AbsolutePressure {
    param rho = 1 [kg/m^3] "density of the medium";
    param cp = 1 [J/(kg*K)] "specific heat capacity of the medium at constant pressure";
    param cv = 1 [J/(kg*K)] "specific heat capacity of the medium at constant volume";
    param lambda = 1 [W/(m*K)] "thermal conductivity of the medium";
    param nu = 1 [m^2/s] "kinematic viscosity of the medium";
    param p = 0 [Pa] "pressure at the port";
    var p_port [Pa] "pressure at flowPort", m_flow_port [kg/s] "mass flow into flowPort",
        h_port [J/kg] "specific enthalpy at flowPort", H_flow_port [W] "enthalpy flow into flowPort",
        T_port [K] "temperature at flowPort", T [K] "temperature of the medium",
        h [J/kg] "specific enthalpy of the medium";
    pole flowPort = (p_port, flow m_flow_port, h_port, flow H_flow_port);
    T_port = h_port/cp;
    T = h/cp;
    h = h_port;
    p_port = p;
    H_flow_port = 0;
}

/// A fan or pump that enforces the volume flow from a to b whatever the pressure (the MSL's
/// Sources.VolumeFlow), without heat exchange: the input `volumeFlow` where
/// `useVolumeFlowInput`, else the parameter `constantVolumeFlow`; the mass `m` of medium it
/// holds stores heat.
component VolumeFlow extends TwoPort {
    const Boolean useVolumeFlowInput = false "= true, if the volume flow is an input";
    param constantVolumeFlow = 1 [m^3/s] "volume flow rate, without the input";
    var volumeFlow [m^3/s] "the volume flow (the input where useVolumeFlowInput)";
    Q_flow = 0;
    0 = if useVolumeFlowInput then 0 else volumeFlow - constantVolumeFlow;
    V_flow = volumeFlow;
}

/// A fan or pump that enforces the pressure increase from a to b whatever the flow (the MSL's
/// Sources.PressureIncrease), `dp = -pressureIncrease`, without heat exchange: the input
/// `pressureIncrease` where `usePressureIncreaseInput`, else the parameter
/// `constantPressureIncrease`.
component PressureIncrease extends TwoPort {
    const Boolean usePressureIncreaseInput = false "= true, if the pressure increase is an input";
    param constantPressureIncrease = 1 [Pa] "pressure increase, without the input";
    var pressureIncrease [Pa] "the pressure increase (the input where usePressureIncreaseInput)";
    Q_flow = 0;
    0 = if usePressureIncreaseInput then 0 else pressureIncrease - constantPressureIncrease;
    dp = -pressureIncrease;
}

/// The pipe's common part (the MSL's Components.Pipe with BaseClasses.SimpleFriction, without
/// its heat port): the pressure drop `dp = pressureDrop + rho*g*h_g`, the friction linear below
/// `V_flowLaminar` (`dpLaminar` there) and adding `k*(V - V_flowLaminar)^2` above it, `k` such
/// that `V_flowNominal` gives `dpNominal`; the part `frictionLoss` of the friction's power
/// heats the medium, with `Q_flowHeatPort` what the heat port brings.
component PartialPipe extends TwoPort {
    param V_flowLaminar = 0.1 [m^3/s] "laminar volume flow";
    param dpLaminar = 0.1 [Pa] "laminar pressure drop";
    param V_flowNominal = 1 [m^3/s] "nominal volume flow";
    param dpNominal = 1 [Pa] "nominal pressure drop";
    param frictionLoss = 0 [1] "part of the friction losses fed to the medium";
    param h_g = 0 [m] "geodetic height, flowPort_b above flowPort_a";
    param g = 9.80665 [m/s^2] "gravitation";
    param dpNomMin = dpLaminar/V_flowLaminar*V_flowNominal [Pa] "the laminar law at V_flowNominal";
    param k = (dpNominal - dpNomMin)/(V_flowNominal - V_flowLaminar)^2 [Pa*s^2/m^6]
        "coefficient of the quadratic friction";
    var pressureDrop [Pa] "friction pressure drop a -> b", volumeFlow [m^3/s] "volume flow a -> b",
        Q_friction [W] "friction losses fed to the medium",
        Q_flowHeatPort [W] "heat flow into the medium at the heat port";
    assert V_flowNominal > V_flowLaminar "SimpleFriction: V_flowNominal has to be > V_flowLaminar";
    assert dpNominal >= dpNomMin "SimpleFriction: dpNominal has to be >= dpLaminar/V_flowLaminar*V_flowNominal";
    pressureDrop = (if volumeFlow > V_flowLaminar then
                        dpLaminar/V_flowLaminar*volumeFlow + k*(volumeFlow - V_flowLaminar)^2
                    else if volumeFlow < -V_flowLaminar then
                        dpLaminar/V_flowLaminar*volumeFlow - k*(volumeFlow + V_flowLaminar)^2
                    else dpLaminar/V_flowLaminar*volumeFlow);
    Q_friction = frictionLoss*volumeFlow*pressureDrop;
    volumeFlow = V_flow;
    dp = pressureDrop + rho*g*h_g;
    Q_flow = Q_flowHeatPort + Q_friction;
}

/// A pipe with friction and an optional heat port (the MSL's Components.Pipe): with
/// `useHeatPort` (a constant) the heat flowing in at `heatPort`, at the temperature `T_q`,
/// heats the medium; without it the pipe exchanges no heat.
component Pipe extends PartialPipe {
    const Boolean useHeatPort = false "= true, if the heat port is enabled";
    var heatPort_T [K] "temperature of the heat port", heatPort_Q_flow [W] "heat flow into the heat port";
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    heatPort_T = T_q;
    Q_flowHeatPort = (if useHeatPort then heatPort_Q_flow else 0);
}

/// A pipe with friction and no heat exchange (the MSL's Components.IsolatedPipe, its Pipe with
/// `useHeatPort = false`).
component IsolatedPipe extends PartialPipe {
    Q_flowHeatPort = 0;
}

/// A pipe with friction whose medium is heated through `heatPort`, at the temperature `T_q`
/// (the MSL's Components.HeatedPipe, its Pipe with `useHeatPort = true`).
component HeatedPipe extends PartialPipe {
    var heatPort_T [K] "temperature of the heat port", heatPort_Q_flow [W] "heat flow into the heat port";
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    heatPort_T = T_q;
    Q_flowHeatPort = heatPort_Q_flow;
}

/// A simple valve (the MSL's Components.Valve): its opening `y` (the input, limited to 0 ...
/// `y1`) gives the flow coefficient `Kv = Kv1*(kv0 + (1 - kv0)*y/y1)` (linear) or
/// `Kv1*kv0*exp(log(1/kv0)*y/y1)` (exponential), measured at `dp0` with a medium of density
/// `rho0`, and the pressure drop `dp = dp0*rho/rho0*(V_flow/Kv)*abs(V_flow/Kv)`; it holds no
/// medium by default (`m = 0`). Where the flow is solved from the pressures, its iteration
/// starts at `V_flowStart`.
component Valve extends PartialTwoPort {
    const m = 0 [kg] "mass of medium (0: no heat stored)";
    param Boolean LinearCharacteristic = true "true: linear, false: exponential characteristic";
    param y1 = 1 [1] "maximum valve opening";
    param Kv1 = 1 [m^3/s] "maximum flow at y = y1 (at dp0, rho0)";
    param kv0 = 0.01 [1] "leakage flow / maximum flow at y = 0";
    param dp0 = 1 [Pa] "standard pressure drop";
    param rho0 = 10 [kg/m^3] "standard medium's density";
    param frictionLoss = 0 [1] "part of the friction losses fed to the medium";
    param V_flowStart = Kv1 [m^3/s] "where the iteration for the flow starts (not 0: the law has no slope there)";
    var y [1] "valve opening, the input", yLim [1] "limited valve opening",
        Kv [m^3/s] "standard flow rate at the opening";
    assert y1 > 0 "Valve characteristic: y1 has to be > 0";
    assert Kv1 > 0 "Valve characteristic: Kv1 has to be > 0";
    assert kv0 > 0 and kv0 < 1 "Valve characteristic: kv0 has to be between 0 and 1";
    0 = (if m > 0 then m*cv*der(T) - (H_flow_a + H_flow_b + Q_flow)
         else H_flow_a + H_flow_b + Q_flow);
    yLim = max(min(y, y1), 0);
    Kv = Kv1*(if LinearCharacteristic then kv0 + (1 - kv0)*yLim/y1 else kv0*exp(log(1/kv0)*yLim/y1));
    dp = dp0*rho/rho0*(V_flow/Kv)*abs(V_flow/Kv);
    Q_flow = frictionLoss*V_flow*dp;
    init V_flow = V_flowStart;
    init m_flow_a = rho*V_flowStart;
}

/// A sensor at one port (the MSL's Interfaces.AbsoluteSensor): no mass and no enthalpy flow.
component AbsoluteSensor {
    param rho = 1 [kg/m^3] "density of the medium";
    param cp = 1 [J/(kg*K)] "specific heat capacity of the medium at constant pressure";
    param cv = 1 [J/(kg*K)] "specific heat capacity of the medium at constant volume";
    param lambda = 1 [W/(m*K)] "thermal conductivity of the medium";
    param nu = 1 [m^2/s] "kinematic viscosity of the medium";
    var p_port [Pa] "pressure at flowPort", m_flow_port [kg/s] "mass flow into flowPort",
        h_port [J/kg] "specific enthalpy at flowPort", H_flow_port [W] "enthalpy flow into flowPort";
    pole flowPort = (p_port, flow m_flow_port, h_port, flow H_flow_port);
    m_flow_port = 0;
    H_flow_port = 0;
}

/// A thermometer at a port: `cp*y = h`, the temperature of the medium there.
component TemperatureSensor extends AbsoluteSensor {
    var y [K] "temperature, the output";
    cp*y = h_port;
}

/// A manometer at a port: `y = p`, the pressure there.
component PressureSensor extends AbsoluteSensor {
    var y [Pa] "pressure, the output";
    y = p_port;
}

/// A volume flow meter in the flow from a to b (the MSL's Sensors.VolumeFlowSensor): `y =
/// V_flow`, with no pressure drop, no heat exchange and no mass of medium.
component VolumeFlowSensor extends PartialTwoPort {
    var y [m^3/s] "volume flow a -> b, the output";
    H_flow_a + H_flow_b + Q_flow = 0;
    dp = 0;
    Q_flow = 0;
    y = V_flow;
}
