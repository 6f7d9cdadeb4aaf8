import heatflow;
import thermal;

/// Water pumped from an ambient through a heated pipe, 0.5 m up, to another ambient: the pipe's
/// medium warms with the time constant m*cv/(m_flow*cp) to the inlet temperature plus
/// Q/(m_flow*cp), the pump raises the pressure by the pipe's friction and height. Beside it, a
/// closed loop of a pump and three pipes, held at 1 bar, one pipe heated: the heat stored in
/// the loop grows by the heat flow. And a pump whose volume flow is negative, from its b to its
/// a: the medium comes from the ambient at the pipe's b end and leaves at its a end.
component HeatedPipes {
    heatflow.Ambient inlet(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6,
                           constantAmbientTemperature = 293.15);
    heatflow.VolumeFlowSensor flowMeter(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6);
    heatflow.VolumeFlow pump(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6,
                             constantVolumeFlow = 1e-4, m = 0.5);
    heatflow.PressureSensor manometer(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6);
    heatflow.HeatedPipe pipe(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6,
                             m = 2, V_flowLaminar = 1e-5, dpLaminar = 100, V_flowNominal = 2e-4,
                             dpNominal = 1e4, h_g = 0.5);
    heatflow.TemperatureSensor thermometer(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6);
    heatflow.Ambient outlet(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6,
                            constantAmbientTemperature = 280);
    thermal.FixedHeatFlow heater(Q_flow = 2000);
    connect(inlet.flowPort, flowMeter.flowPort_a);
    connect(flowMeter.flowPort_b, pump.flowPort_a);
    connect(pump.flowPort_b, pipe.flowPort_a, manometer.flowPort);
    connect(pipe.flowPort_b, outlet.flowPort, thermometer.flowPort);
    connect(heater.port, pipe.heatPort);

    heatflow.VolumeFlow pump2(constantVolumeFlow = 0.5, m = 0.5, T0 = 300);
    heatflow.Pipe heated2(useHeatPort = true, m = 2, T0 = 310);
    heatflow.IsolatedPipe isolated2(m = 1.5, T0 = 290, V_flowLaminar = 0.1, dpLaminar = 1, V_flowNominal = 1,
                                    dpNominal = 20);
    heatflow.Pipe plain2(m = 1, T0 = 305);
    heatflow.AbsolutePressure level(p = 1e5);
    thermal.FixedHeatFlow heater2(Q_flow = 3);
    connect(pump2.flowPort_b, heated2.flowPort_a);
    connect(heated2.flowPort_b, isolated2.flowPort_a);
    connect(isolated2.flowPort_b, plain2.flowPort_a);
    connect(plain2.flowPort_b, pump2.flowPort_a, level.flowPort);
    connect(heater2.port, heated2.heatPort);

    heatflow.Ambient source3(constantAmbientTemperature = 330);
    heatflow.Pipe pipe3(m = 1e-3, tapT = 0.5);
    heatflow.VolumeFlow pump3(constantVolumeFlow = -2e-4, m = 1e-3);
    heatflow.Ambient sink3(constantAmbientTemperature = 280);
    connect(source3.flowPort, pipe3.flowPort_b);
    connect(pipe3.flowPort_a, pump3.flowPort_b);
    connect(pump3.flowPort_a, sink3.flowPort);

    simulate {
        stop = 60;
        output = 0.05;
        record = (pipe.T, pipe.T_q, thermometer.y, outlet.T_port, manometer.y, flowMeter.y,
                  pipe.dp, pipe.pressureDrop, pump.dp, pump.T, inlet.m_flow_port, outlet.H_flow_port,
                  pump2.T, heated2.T, isolated2.T, plain2.T, isolated2.dp, heated2.dp, plain2.dp,
                  pump2.dp, pump2.p_a, level.m_flow_port, heated2.heatPort_T, plain2.heatPort_Q_flow,
                  pipe3.T, pipe3.T_a, pipe3.T_b, pipe3.dT, pipe3.heatPort_T, pump3.T, sink3.T_port,
                  source3.H_flow_port);
    }
}
