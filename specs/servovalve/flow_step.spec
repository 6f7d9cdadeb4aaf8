import servovalve;
import hydraulics;

/// The paper's servovalve as a flow valve: its spool meters the main stage's four edges
/// (`hydraulics.SpoolValve4`, as in the servo drive) between the supply and the tank, the load
/// ports A and B joined by a short line, so that the valve pressure drop `ps - pt` lies over
/// the two edges of the flow path, as a datasheet's no-load flow is measured. A step of the
/// coil voltage to `Uamp` (10 V would be the paper's rated current Imax, 0.05 A).
component FlowStep {
    param Uamp = 8 [V] "amplitude of the voltage step (8 V, as in Fig. 4: 80 % of the rated current)";
    param tstep = 0.001 [s] "rise time of the voltage";
    param ps = 2.1e7 [Pa] "supply pressure";
    param pt = 1.5e6 [Pa] "tank pressure";
    var q [m^3/s] "load flow, A to B";
    Servovalve sv(p1 = ps, p10 = pt);
    hydraulics.SpoolValve4 valve;
    hydraulics.PressureSource supply(p0 = ps);
    hydraulics.Tank tank(p0 = pt);
    connect(supply.port, valve.P);
    connect(tank.port, valve.T);
    hydraulics.Volume line(V = 1e-6, p_start = (ps + pt)/2);  // 1 cm^3 between A and B
    connect(valve.A, valve.B, line.port);
    valve.z = sv.z;
    sv.U = Uamp*ramp(time, 0, tstep);
    q = -valve.q_A;
    simulate {
        stop = 0.03;
        output = 1e-4;
        record = (q, sv.I, sv.z);
    }
}
