package servovalve;

import "torque_motor.spec";
import "nozzle_flapper.spec";
import "spool.spec";

/// Two-stage electro-hydraulic servovalve (Grossschmidt & Harf 2012, Fig. 1): torque motor TM,
/// nozzle-flapper pilot stage NF and spool SP with the feedback spring, connected by poles.
/// The geometry the three share is declared here once and handed down, so that a change of one
/// value cannot leave the parts inconsistent.
component Servovalve {
    param E = 2.1e11 [Pa]      "modulus of elasticity";
    param ltu = 0.0075 [m]     "flexure tube length";
    param l1 = 0.0105 [m]      "distance between the armature and the nozzle axis";
    param l2 = 0.020 [m]       "distance between the nozzle axis and the feedback spring end";
    param dtu = 0.0038 [m]     "flexure tube outer diameter";
    param ds = 0.003 [m]       "flexure tube inner diameter";
    param dsp = 8e-3 [m]       "spool diameter";
    param p1 = 2.1e7 [Pa]      "supply pressure (gauge)";
    param p10 = 1.5e6 [Pa]     "outlet pressure (gauge)";
    const stops = 0            "1: the spool has end stops at +-zmax (events)";

    var U [V]      "input voltage",
        I [A]      "coil current",
        h [m]      "flapper shift",
        z [m]      "spool displacement",
        dp [Pa]    "pressure difference of the spool ends";

    TorqueMotor tm(E = E, ltu = ltu, dtu = dtu, ds = ds, l1 = l1, l2 = l2);
    NozzleFlapper nf(l1 = l1, ltu = ltu, dsp = dsp);
    Spool sp(E = E, ltu = ltu, dtu = dtu, ds = ds, l1 = l1, l2 = l2, dz = dsp, stops = stops);

    tm.nf = nf.tm;
    tm.sp = sp.tm;
    nf.sp = sp.nf;
    nf.p1 = p1;
    nf.p10 = p10;
    init nf.IE4.p = p10;     // the flapper chamber is a little above the outlet pressure

    U = tm.U;
    I = tm.I;
    h = nf.h;
    z = sp.z;
    dp = nf.dp;
}
