import thermal;

/// A hot body cools by radiation into a room held at 300 K, through a heat flow meter; two
/// bodies exchange heat through two thermal resistors in series, watched by a relative
/// thermometer; a body heated by a temperature-dependent heat flow.
component ThermalRadiation {
    thermal.HeatCapacitor body(C = 1000);
    thermal.BodyRadiation radiation(Gr = 0.5);
    thermal.HeatFlowSensor meter;
    thermal.FixedTemperature room(T = 300);
    connect(body.port, radiation.port_a);
    connect(radiation.port_b, meter.port_a);
    connect(meter.port_b, room.port);
    init body.T = 500;

    thermal.HeatCapacitor c1(C = 200);
    thermal.HeatCapacitor c2(C = 300);
    thermal.ThermalResistor r1(R = 0.1);
    thermal.ThermalResistor r2(R = 0.15);
    thermal.RelTemperatureSensor difference;
    connect(c1.port, r1.port_a, difference.port_a);
    connect(r1.port_b, r2.port_a);
    connect(r2.port_b, c2.port, difference.port_b);
    init c1.T = 400;
    init c2.T = 300;

    thermal.HeatCapacitor heated(C = 50);
    thermal.FixedHeatFlow heater(Q_flow = 10, T_ref = 300, alpha = 0.01);
    connect(heater.port, heated.port);
    init heated.T = 300;

    simulate {
        stop = 100;
        output = 0.1;
        record = (body.T, meter.Q_flow, radiation.Q_flow, c1.T, c2.T, difference.T_rel, r1.dT,
                  r2.Q_flow, heated.T);
    }
}
