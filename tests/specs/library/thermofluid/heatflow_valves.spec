import heatflow;

/// A pump of constant pressure increase drives water from an ambient through two valves in
/// parallel, one linear and opening along a ramp, one exponential and half open, then through
/// a pipe to another ambient: the flow is where the valves' and the pipe's drops add up to the
/// pump's increase; the pump's medium warms to the inlet's temperature.
component Valves {
    heatflow.Ambient inlet(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6,
                           constantAmbientTemperature = 300);
    heatflow.PressureIncrease pump(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6,
                                   constantPressureIncrease = 5e4, m = 0.1);
    heatflow.Valve linear(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6,
                          Kv1 = 1e-3, dp0 = 1e5, rho0 = 1000, kv0 = 0.01);
    heatflow.Valve exponential(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6,
                               LinearCharacteristic = false, Kv1 = 1e-3, dp0 = 1e5, rho0 = 1000,
                               kv0 = 0.05);
    heatflow.IsolatedPipe pipe(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6,
                               V_flowLaminar = 1e-5, dpLaminar = 100, V_flowNominal = 1e-3,
                               dpNominal = 2e4, T0 = 300);
    heatflow.Ambient outlet(rho = 995.6, cp = 4177, cv = 4177, lambda = 0.615, nu = 0.8e-6);
    connect(inlet.flowPort, pump.flowPort_a);
    connect(pump.flowPort_b, linear.flowPort_a, exponential.flowPort_a);
    connect(linear.flowPort_b, exponential.flowPort_b, pipe.flowPort_a);
    connect(pipe.flowPort_b, outlet.flowPort);
    linear.y = 0.2 + 0.8*time/10;
    exponential.y = 0.5;
    simulate {
        stop = 10;
        output = 0.05;
        record = (linear.V_flow, linear.dp, linear.Kv, exponential.V_flow, exponential.dp,
                  exponential.Kv, pipe.V_flow, pipe.dp, pump.T, pump.V_flow, linear.T);
    }
}
