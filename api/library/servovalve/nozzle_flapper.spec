package servovalve;

import hydraulics;

/// NF: nozzle-and-flapper pilot valve, a scheme of multi-poles: resistors R1..R8, nozzles N1, N2
/// and tees IE1..IE4 in the double nozzle-flapper bridge
///
///     p1 -R1- IE1 -R2- IE2 -R6- N1 -.             IE2 -R4- spool end (p5)
///                 `-R3- IE3 -R7- N2 -+- IE4 -R8- p10    IE3 -R5- spool end (p6)
///
/// In: armature angles `th1`, `th2`, spool velocity `v` (unused: the spool end chambers take no
/// flow), supply and outlet pressures `p1`, `p10`. Out: `dp`, `Fhd`, `Thd`, `h`, `qV1`, `qV8`.
component NozzleFlapper {
    param AL = 75                "laminar friction coefficient";
    param dnoz = 4e-4 [m]        "nozzle diameter";
    param hsymm = 4e-5 [m]       "flapper-nozzle distance in the symmetric position";
    param lrn = 5e-4 [m]         "jet length of the nozzles";
    param mu1 = 0.7              "discharge coefficient of R1, R4..R8";
    param mu2 = 0.63             "discharge coefficient of R2, R3";
    param munoz = 0.65           "discharge coefficient of the nozzles";
    param dr1 = 2e-3 [m];        param lr1 = 5e-4 [m];
    param dr2 = 0.22e-3 [m];     param lr2 = 2e-4 [m];
    param dr3 = 0.22e-3 [m];     param lr3 = 2e-4 [m];
    param dr4 = 1e-3 [m];        param lr4 = 1e-3 [m];
    param dr5 = 1e-3 [m];        param lr5 = 1e-3 [m];
    param dr6 = 0.8e-3 [m];      param lr6 = 5e-4 [m];
    param dr7 = 0.8e-3 [m];      param lr7 = 5e-4 [m];
    param dr8 = 1.6e-3 [m];      param lr8 = 1e-3 [m];
    param l1 [m]                 "distance between the armature and the nozzle axis";
    param ltu [m]                "flexure tube length";
    param dsp [m]                "spool diameter";

    var th1 [rad]     "armature angle",
        th2 [rad]     "armature angle due to the feedback",
        v [m/s]       "spool velocity",
        p1 [Pa]       "supply pressure",
        p10 [Pa]      "outlet pressure",
        dp [Pa]       "pressure difference of the spool ends",
        Fhd [N]       "force of the fluid jets on the flapper",
        Thd [N*m]     "torque of the fluid jets on the flapper",
        h [m]         "flapper shift from the symmetric position",
        qV1 [m^3/s]   "inlet flow",
        qV8 [m^3/s]   "outlet flow",
        A [m^2]       "active area of the spool ends",
        Anoz [m^2]    "passage area of the nozzles";
    pole tm = (th1, Thd);
    pole sp = (th2, v, dp, Thd);

    Resistor R1(d = dr1, lr = lr1, mu = mu1, AL = AL);
    Resistor R2(d = dr2, lr = lr2, mu = mu2, AL = AL);
    Resistor R3(d = dr3, lr = lr3, mu = mu2, AL = AL);
    Resistor R4(d = dr4, lr = lr4, mu = mu1, AL = AL);
    Resistor R5(d = dr5, lr = lr5, mu = mu1, AL = AL);
    Resistor R6(d = dr6, lr = lr6, mu = mu1, AL = AL);
    Resistor R7(d = dr7, lr = lr7, mu = mu1, AL = AL);
    Resistor R8(d = dr8, lr = lr8, mu = mu1, AL = AL);
    Nozzle N1(dnoz = dnoz, lrn = lrn, munoz = munoz, AL = AL);
    Nozzle N2(dnoz = dnoz, lrn = lrn, munoz = munoz, AL = AL);
    Tee IE1;
    Tee IE2;
    Tee IE3;
    Tee IE4;
    /// the spool end chambers, pressure taps without flow (see the model's decision 2)
    Cap end5;
    Cap end6;

    // the bridge
    R1.p_in = p1;
    R1.b = IE1.trunk;
    IE1.branch1 = R2.a;
    IE1.branch2 = R3.a;
    R2.b = IE2.trunk;
    R3.b = IE3.trunk;
    IE2.branch1 = R4.a;
    IE3.branch1 = R5.a;
    R4.b = end5.a;
    R5.b = end6.a;
    IE2.branch2 = R6.a;
    IE3.branch2 = R7.a;
    R6.b = N1.a;
    R7.b = N2.a;
    N1.b = IE4.branch1;
    N2.b = IE4.branch2;
    IE4.trunk = R8.a;
    R8.p_out = p10;

    // the flapper between the nozzles
    assert abs(h) < hsymm "the flapper closes a nozzle (|h| >= hsymm): the nozzle-flapper law no longer holds";
    h = (l1 - ltu)*(th1 - th2);
    N1.gap = hsymm - h;
    N2.gap = hsymm + h;

    // outputs
    A = pi*dsp^2/4;
    Anoz = pi*dnoz^2/4;
    dp = end5.p - end6.p;
    Fhd = (N1.p_in - N2.p_in)*Anoz + (N1.oil.rho*N1.q*abs(N1.q) - N2.oil.rho*N2.q*abs(N2.q))/Anoz;
    Thd = ltu*Fhd;
    qV1 = R1.q;
    qV8 = R8.q;

    // The loop through the bridge is best iterated on the flapper position and the nozzle flows
    // and pressure; given them, everything else follows explicitly. Start: the symmetric bridge
    // at rest (the chamber pressure p9 starts at p10, set where p10 is known).
    tear h, N1.q, N2.q, IE4.p;
    init h = 0;
    init N1.q = 4e-6;
    init N2.q = 4e-6;
}
