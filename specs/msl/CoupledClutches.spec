import rotational;
import blocks;

/// Modelica.Mechanics.Rotational.Examples.CoupledClutches: a drive train of four inertias
/// joined by three clutches, which are pressed at different times: a variable structure of
/// 2^3 configurations, each clutch sliding backward or forward or stuck. J1, spinning at 10
/// rad/s and driven by a fast sine torque, is coupled to J2 by clutch1, pressed by a slow cosine
/// from the start and released where it turns negative; clutch2 couples J3 from T2 on, clutch3
/// J4 from T3 on. Written as the Modelica original: each clutch is PartialFriction's state
/// machine (`mode` -1, 0, 1, or 2 while free; `startForward`, `startBackward`, `locked` from
/// `pre(mode)`).
component CoupledClutches {
    param f = 0.2 [Hz] "frequency of the cosine that presses clutch1";
    param T2 = 0.4 [s] "time when clutch2 is pressed";
    param T3 = 0.9 [s] "time when clutch3 is pressed";
    rotational.Fixed fixed;
    rotational.Torque torque(useSupport = true);
    blocks.Sine sin1(amplitude = 10, f = 5);
    rotational.Inertia J1(J = 1);
    rotational.Clutch clutch1(peak = 1.1, fn_max = 20);
    blocks.Sine sin2(amplitude = 1, f = f, phase = pi/2);
    rotational.Inertia J2(J = 1);
    rotational.Clutch clutch2(peak = 1.1, fn_max = 20);
    blocks.Step step1(startTime = T2);
    rotational.Inertia J3(J = 1);
    rotational.Clutch clutch3(peak = 1.1, fn_max = 20);
    blocks.Step step2(startTime = T3);
    rotational.Inertia J4(J = 1);
    connect(torque.flange, J1.flange_a);
    connect(J1.flange_b, clutch1.flange_a);
    connect(clutch1.flange_b, J2.flange_a);
    connect(J2.flange_b, clutch2.flange_a);
    connect(clutch2.flange_b, J3.flange_a);
    connect(J3.flange_b, clutch3.flange_a);
    connect(clutch3.flange_b, J4.flange_a);
    connect(fixed.flange, torque.support);
    torque.tau = sin1.y;
    clutch1.f_normalized = sin2.y;
    clutch2.f_normalized = step1.y;
    clutch3.f_normalized = step2.y;
    init J1.phi = 0;
    init J1.w = 10;
    init J2.phi = 0;
    init J2.w = 0;
    init J3.phi = 0;
    init J3.w = 0;
    init J4.phi = 0;
    init J4.w = 0;
    simulate {
        start = 0;
        stop = 1.5;
        output = 0.001;
        rtol = 1e-6;
        events = true;
        record = (J1.phi, J1.w, clutch1.phi_rel, clutch1.w_rel, clutch2.phi_rel, clutch2.w_rel,
                  clutch3.phi_rel, clutch3.w_rel,
                  clutch1.mode, clutch1.startBackward, clutch1.startForward,
                  clutch2.mode, clutch2.startBackward, clutch2.startForward,
                  clutch3.mode, clutch3.startBackward, clutch3.startForward);
    }
}
