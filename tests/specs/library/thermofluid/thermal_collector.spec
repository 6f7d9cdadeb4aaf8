import thermal;

/// Three bodies cool through their own resistors into a collector whose port is held at a
/// rising temperature: each follows its own first-order lag to the ramp, and the collector
/// passes the sum of their heat flows to the room.
component ThermalCollector3 {
    thermal.HeatCapacitor b1(C = 10);
    thermal.HeatCapacitor b2(C = 20);
    thermal.HeatCapacitor b3(C = 40);
    thermal.ThermalResistor r1(R = 0.5);
    thermal.ThermalResistor r2(R = 0.5);
    thermal.ThermalResistor r3(R = 0.5);
    thermal.ThermalCollector collector;
    thermal.HeatFlowSensor meter;
    thermal.PrescribedTemperature room;
    connect(b1.port, r1.port_a);
    connect(b2.port, r2.port_a);
    connect(b3.port, r3.port_a);
    connect(r1.port_b, collector.port_a1);
    connect(r2.port_b, collector.port_a2);
    connect(r3.port_b, collector.port_a3);
    connect(collector.port_b, meter.port_a);
    connect(meter.port_b, room.port);
    room.T = 300 + 2*time;
    init b1.T = 350;
    init b2.T = 320;
    init b3.T = 290;
    simulate {
        stop = 60;
        output = 0.1;
        record = (b1.T, b2.T, b3.T, meter.Q_flow, collector.T_a2, collector.Q_a4, room.Q);
    }
}
