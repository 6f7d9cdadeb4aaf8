import hydraulics;

/// The datasheet servovalve (`hydraulics.ServovalveDatasheet`) in the circuit of
/// `flow_step.spec`: the load ports joined by the same short line, the coil current stepped to
/// `Uamp/R_coil` (the paper's coil: 10 V is its rated current, 0.05 A). Its rated flow `Q_r` and
/// -90 deg frequency `f90` are what `polesynth fit` finds from the paper's valve.
component DatasheetStep {
    param Uamp = 8 [V] "amplitude of the voltage step (8 V, as in Fig. 4: 80 % of the rated current)";
    param tstep = 0.001 [s] "rise time of the voltage";
    param R_coil = 200 [Ohm] "coil resistance of the paper's torque motor";
    param Q_r = 1e-3 [m^3/s] "rated flow at the rated current and the valve drop ps - pt";
    param f90 = 100 [Hz] "frequency at which the spool lags 90 deg";
    param D = 0.7 [1] "damping ratio of the spool";
    param ps = 2.1e7 [Pa] "supply pressure";
    param pt = 1.5e6 [Pa] "tank pressure";
    var q [m^3/s] "load flow, A to B";
    hydraulics.ServovalveDatasheet sv(Q_r = Q_r, dp_r = ps - pt, I_r = 0.05, f90 = f90, D = D);
    hydraulics.PressureSource supply(p0 = ps);
    hydraulics.Tank tank(p0 = pt);
    connect(supply.port, sv.P);
    connect(tank.port, sv.T);
    hydraulics.Volume line(V = 1e-6, p_start = (ps + pt)/2);  // 1 cm^3 between A and B
    connect(sv.A, sv.B, line.port);
    sv.i = Uamp/R_coil*ramp(time, 0, tstep);
    q = -sv.q_A;
    simulate {
        stop = 0.03;
        output = 1e-4;
        record = (q);
    }
}
