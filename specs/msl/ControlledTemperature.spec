import electrical;
import thermal;
import blocks;

/// Modelica.Thermal.HeatTransfer.Examples.ControlledTemperature: a heating resistor held near
/// a rising reference temperature by an on-off controller with hysteresis, which switches its
/// supply.
component ControlledTemperature {
    param TAmb = 293.15 [K] "ambient temperature";
    param TDif = 2 [K] "bandwidth of the controller";
    electrical.Ground ground;
    electrical.ConstantVoltage constantVoltage(V = 10);
    thermal.HeatCapacitor heatCapacitor(C = 1);
    electrical.HeatingResistor resistor(R_ref = 10, T_ref = 293.15, alpha = 1/255);
    thermal.FixedTemperature fixedTemperature(T = TAmb);
    thermal.ThermalConductor thermalConductor(G = 0.1);
    electrical.IdealOpeningSwitch idealSwitch;
    connect(constantVoltage.n, resistor.n, ground.p);
    connect(resistor.heatPort, thermalConductor.port_a, heatCapacitor.port);
    connect(thermalConductor.port_b, fixedTemperature.port);
    connect(constantVoltage.p, idealSwitch.p);
    connect(idealSwitch.n, resistor.p);
    init heatCapacitor.T = TAmb;

    blocks.OnOffController onOffController(bandwidth = TDif);
    onOffController.reference = 25 + 25*ramp(time, 2, 8);   // degC
    onOffController.u = resistor.T - 273.15;                 // the sensor, in degC
    idealSwitch.control = not onOffController.y;             // open while off
    simulate {
        start = 0;
        stop = 10;
        output = 0.001;
        rtol = 1e-6;
        record = (heatCapacitor.T, onOffController.y);
    }
}
