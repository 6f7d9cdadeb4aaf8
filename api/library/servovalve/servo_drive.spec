package servovalve;

import "servovalve.spec";
import hydraulics;
import translational;

/// A hydraulic position servo drive: the servovalve's spool meters oil through four edges
/// between supply, tank and the load ports A and B; two lines lead to a double-acting cylinder
/// that moves a mass against a load force; a proportional controller drives the servovalve's
/// coil with the position error, through an amplifier limited to `Umax`.
component ServoDrive {
    param Kp = 1000 [V/m] "gain of the position controller";
    param Umax = 10 [V] "output limit of the servo amplifier";
    param ps = 2.1e7 [Pa] "supply pressure";
    param pt = 1.5e6 [Pa] "tank pressure";
    param F_load = 0 [N] "constant load force, against the positive direction";
    param m_load = 50 [kg] "mass of the load";
    param x0 = 0.1 [m] "position at the start";
    param L_line = 0.5 [m] "length of each line between the valve and the cylinder";
    param d_line = 0.008 [m] "inner diameter of the lines";
    var x_ref [m] "commanded position", x [m] "position of the load", err [m] "position error",
        p_A [Pa] "pressure in chamber a", p_B [Pa] "pressure in chamber b";

    Servovalve sv(p1 = ps, p10 = pt);
    hydraulics.SpoolValve4 valve;
    hydraulics.PressureSource supply(p0 = ps);
    hydraulics.Tank tank(p0 = pt);
    hydraulics.Pipeline lineA(N = 2, L = L_line, d = d_line, p_start = (ps + pt)/2);
    hydraulics.Pipeline lineB(N = 2, L = L_line, d = d_line, p_start = (ps + pt)/2);
    hydraulics.Cylinder cylinder(s_start = x0, pa_start = (ps + pt)/2, pb_start = (ps + pt)/2,
                                d = 2000);
    translational.Mass load(m = m_load);
    translational.ForceFixed loadForce;

    connect(supply.port, valve.P);
    connect(tank.port, valve.T);
    connect(valve.A, lineA.a);
    connect(lineA.b, cylinder.a);
    connect(valve.B, lineB.a);
    connect(lineB.b, cylinder.b);
    connect(cylinder.flange, load.flange_a);
    connect(load.flange_b, loadForce.flange);
    valve.z = sv.z;
    loadForce.f = -F_load;

    x = load.s;
    err = x_ref - x;
    sv.U = min(max(Kp*err, -Umax), Umax);
    p_A = cylinder.p_a;
    p_B = cylinder.p_b;
}
