import hydraulics;

/// Three 4/3 proportional valves between a 100 bar supply and the tank, their load ports held
/// at pressures that put the nominal drop over each open edge: one commanded fully open, whose
/// spool follows its second-order lag and then passes the nominal flow, one overlapped and
/// commanded to -0.6, one centred with its load ports blocked (closed volumes), which only
/// leaks. Three servovalves on the same supply: one at its rated current with A and B joined
/// by a small volume (the rated valve drop over its two edges), one driven by a sine at its
/// -90 deg frequency, one centred with its load ports blocked.
component DirectionalValves {
    hydraulics.PressureSource supply(p0 = 1e7);
    hydraulics.Tank tank;

    hydraulics.ProportionalValve43 full(Q_nom = 6.667e-4, dp_nom = 5e5, f0 = 60, D = 0.8, Q_leak = 0);
    hydraulics.PressureSource fullA(p0 = 1e7 - 5e5);
    hydraulics.PressureSource fullB(p0 = 5e5);
    connect(full.A, fullA.port);
    connect(full.B, fullB.port);
    full.u = 1;

    hydraulics.ProportionalValve43 lapped(Q_nom = 6.667e-4, dp_nom = 5e5, lap = 0.2, f0 = 60, D = 0.8,
                                          Q_leak = 0);
    hydraulics.PressureSource lappedA(p0 = 5e5);
    hydraulics.PressureSource lappedB(p0 = 1e7 - 5e5);
    connect(lapped.A, lappedA.port);
    connect(lapped.B, lappedB.port);
    lapped.u = -0.6;

    hydraulics.ProportionalValve43 centred(Q_leak = 1.667e-6, dp_leak = 1e7);
    hydraulics.Volume centredA(V = 1e-5, p_start = 5e6);
    hydraulics.Volume centredB(V = 1e-5, p_start = 5e6);
    connect(centred.A, centredA.port);
    connect(centred.B, centredB.port);
    centred.u = 0;

    hydraulics.ServovalveDatasheet rated(Q_r = 6.333e-4, dp_r = 1e7, I_r = 0.015, f90 = 120, D = 0.7);
    hydraulics.Volume ratedAB(V = 1e-5);
    connect(rated.A, rated.B, ratedAB.port);
    rated.i = 0.015;

    hydraulics.ServovalveDatasheet swept(Q_r = 6.333e-4, dp_r = 1e7, I_r = 0.015, f90 = 120, D = 0.7);
    hydraulics.Volume sweptAB(V = 1e-5);
    connect(swept.A, swept.B, sweptAB.port);
    swept.i = 0.5*0.015*sin(2*pi*120*time);

    hydraulics.ServovalveDatasheet closed(dp_r = 1e7, Q_leak = 1e-5);
    hydraulics.Volume closedA(V = 1e-5, p_start = 5e6);
    hydraulics.Volume closedB(V = 1e-5, p_start = 5e6);
    connect(closed.A, closedA.port);
    connect(closed.B, closedB.port);
    closed.i = 0;

    connect(supply.port, full.P, lapped.P, centred.P, rated.P, swept.P, closed.P);
    connect(tank.port, full.T, lapped.T, centred.T, rated.T, swept.T, closed.T);

    simulate {
        stop = 0.1;
        output = 1e-4;
        record = (full.x, full.q_PA, full.q_BT, full.q_PB, full.q_P, lapped.x, lapped.q_PB,
                  lapped.q_AT, lapped.q_PA, centred.q_P, centred.p_A, rated.x, rated.q_P,
                  rated.p_A, swept.x, closed.q_P, closed.p_A);
    }
}
