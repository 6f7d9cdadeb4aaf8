import electrical;
import rotational;
import machines;

/// Modelica.Electrical.Machines.Examples.DCMachines.DCPM_Start: a permanent-magnet DC machine
/// started by an armature voltage ramp, accelerating a load inertia; at `tStep` the load
/// torque steps on.
component DCPM_Start {
    param Va = 100 [V] "armature voltage after the ramp";
    param tStart = 0.2 [s] "start of the voltage ramp";
    param tRamp = 0.8 [s] "duration of the voltage ramp";
    param TLoad = 63.66 [N*m] "nominal load torque";
    param tStep = 1.5 [s] "time of the load torque step";
    param JLoad = 0.15 [kg*m^2] "load inertia";
    machines.DC_PermanentMagnet dcpm;
    electrical.RampVoltage signalVoltage(V = Va, duration = tRamp, startTime = tStart);
    electrical.Ground ground;
    rotational.Inertia loadInertia(J = JLoad);
    rotational.TorqueStep loadTorqueStep(startTime = tStep, stepTorque = -TLoad);
    connect(signalVoltage.p, dcpm.pin_ap);
    connect(signalVoltage.n, ground.p, dcpm.pin_an);
    connect(dcpm.flange, loadInertia.flange_a);
    connect(loadInertia.flange_b, loadTorqueStep.flange);
    init dcpm.la.i = 0;
    init loadInertia.phi = 0;
    init loadInertia.w = 0;
    simulate {
        start = 0;
        stop = 2;
        output = 0.0001;
        rtol = 1e-6;
        record = (dcpm.la.i, loadInertia.phi, loadInertia.w);
    }
}
