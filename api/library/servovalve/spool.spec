package servovalve;

/// SP: spool in sleeve with the elastic feedback spring to the flapper.
/// In: `dp`, `Thd`, `th1`, `x1` (and the flow forces `F13`, `F24`). Out: `Fz`, `th2`, `v`, `z`.
/// The geometry it shares with TM and NF (E, ltu, l1, l2, dtu, ds, dz) comes from the servovalve.
component Spool {
    param d1 = 0.0005 [m]      "feedback spring, minor diameter";
    param d2 = 0.00119 [m]     "feedback spring, major diameter";
    param l3 = 0.004 [m]       "distance between the nozzle axis and the end of the rigid flapper";
    param Ffr = 0.4 [N]        "friction force of the spool";
    param vf = 1e-3 [m/s]      "velocity scale of the regularised friction";
    param hsp = 15 [N*s/m]     "damping coefficient of the spool";
    param msp = 1e-2 [kg]      "mass of the spool";
    param zmax = 6.8e-4 [m]    "rated spool stroke; with `stops = 1`, where the end stops are";
    const stops = 0            "1: the spool rests on end stops at +-zmax; 0: its travel is free";
    param F13 = 0 [N]          "flow force of the jets through slots 1 and 3";
    param F24 = 0 [N]          "flow force of the jets through slots 2 and 4";
    param E [Pa]               "modulus of elasticity";
    param ltu [m]              "flexure tube length";
    param dtu [m]              "flexure tube outer diameter";
    param ds [m]               "flexure tube inner diameter";
    param l1 [m]               "distance between the armature and the nozzle axis";
    param l2 [m]               "distance between the nozzle axis and the spring end";
    param dz [m]               "spool diameter";

    var dp [Pa]       "pressure difference of the spool ends",
        Thd [N*m]     "torque of the fluid jets on the flapper",
        th1 [rad]     "armature angle",
        x1 [m]        "bending displacement of the flexure tube due to the torque motor",
        Fz [N]        "force in the feedback spring",
        th2 [rad]     "armature angle due to the feedback",
        v [m/s]       "spool velocity",
        z [m]         "spool displacement",
        A [m^2]       "active area of the spool ends",
        Jf [m^4]      "bending moment of inertia of the feedback spring",
        Jtu [m^4]     "bending moment of inertia of the flexure tube",
        cz [N/m]      "bending stiffness of the feedback spring",
        l [m]         "distance between the armature and the spring force",
        Tz [N*m]      "torque of the feedback force",
        x2 [m]        "bending displacement of the flexure tube due to the feedback",
        x [m]         "net bending displacement of the flexure tube";
    pole tm = (th1, x1, Fz);
    pole nf = (th2, v, dp, Thd);

    A = pi*dz^2/4;
    Jf = pi*(d1^4 + d1^3*d2 + d1^2*d2^2 + d1*d2^3 + d2^4)/(5*64);
    Jtu = pi*dtu^4/64*(1 - (ds/dtu)^4);
    cz = 3*E*Jf/(l2 - l3)^3;
    l = l1 + l2;
    Tz = ltu*Fz;
    x2 = ltu^2/(3*E*Jtu)*(Tz + Thd);
    x = x1 - x2;
    th2 = ltu/(2*E*Jtu)*(Tz + Thd);
    Fz = cz*(z + l*(th1 - th2) - x);
    der(z) = v;
    var Fnet [N] "net force on the spool";
    Fnet = A*dp - Ffr*tanh(v/vf) - hsp*v - F13 - F24 - Fz;
    for k in 1:1 - stops { der(v) = Fnet/msp; }
    // the end stops: the spool hits one, stops dead, and rests there while the net force
    // presses it on; the stop releases it where the force turns
    for k in 1:stops {
        der(v) = (if z >= zmax and Fnet > 0 or z <= -zmax and Fnet < 0 then 0 else Fnet/msp);
        when z >= zmax and v > 0 { reinit(v, 0); }
        when z <= -zmax and v < 0 { reinit(v, 0); }
    }
}
