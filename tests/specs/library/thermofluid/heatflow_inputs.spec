import heatflow;

/// The MSL's input options of the FluidHeatFlow sources: an ambient whose pressure and
/// temperature are inputs feeds a fan whose volume flow is an input, through a pipe to an
/// ambient; a pump whose pressure increase is an input drives a pipe between two ambients.
component SourceInputs {
    heatflow.Ambient inlet(usePressureInput = true, useTemperatureInput = true);
    heatflow.VolumeFlow fan(useVolumeFlowInput = true, m = 0.1, T0 = 300);
    heatflow.IsolatedPipe pipe(V_flowLaminar = 0.1, dpLaminar = 1e3, V_flowNominal = 1,
                               dpNominal = 1e4, T0 = 300);
    heatflow.Ambient outlet;
    connect(inlet.flowPort, fan.flowPort_a);
    connect(fan.flowPort_b, pipe.flowPort_a);
    connect(pipe.flowPort_b, outlet.flowPort);
    inlet.ambientPressure = 1e5 + 1e4*time;
    inlet.ambientTemperature = 300 + 10*time;
    fan.volumeFlow = 0.01*(1 + time);

    heatflow.Ambient source2;
    heatflow.PressureIncrease pump(usePressureIncreaseInput = true, m = 0.1, T0 = 300);
    heatflow.IsolatedPipe pipe2(V_flowLaminar = 0.1, dpLaminar = 1e3, V_flowNominal = 1,
                                dpNominal = 1e4, T0 = 300);
    heatflow.Ambient sink2;
    connect(source2.flowPort, pump.flowPort_a);
    connect(pump.flowPort_b, pipe2.flowPort_a);
    connect(pipe2.flowPort_b, sink2.flowPort);
    pump.pressureIncrease = 500*(1 + time);
    simulate {
        stop = 1;
        output = 0.1;
        record = (inlet.p_port, inlet.T, fan.V_flow, pipe2.V_flow, pump.dp);
    }
}
