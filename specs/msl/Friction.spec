import translational;
import blocks;

/// Modelica.Mechanics.Translational.Examples.Friction: three ways to slide with Stribeck
/// friction, driven by one slow sine force. (1) a mass with stops and friction pushed by the
/// sine: stuck until the force passes 1.001*(F_Coulomb + F_Stribeck), then it follows the
/// Stribeck curve back and forth; (2) the same as a plain mass on a SupportFriction whose table
/// is the Stribeck curve sampled at 50 speeds (it breaks away at the table's 15 N, not 1.001
/// times that, so a little earlier); (3) a mass thrown against its left stop,
/// put there at rest, then pushed off again by a compressed spring until friction holds it.
/// Written as the Modelica original: the friction elements are PartialFriction's state machine
/// (`mode`, `startForward`, `startBackward`, `locked` from `pre(mode)`).
component Friction {
    param F_prop = 1 [N*s/m] "velocity dependent friction";
    param F_Coulomb = 5 [N] "Coulomb force";
    param F_Stribeck = 10 [N] "Stribeck effect";
    param fexp = 2 [s/m] "exponential decay of the Stribeck effect";
    param v_max = 12 [m/s] "largest speed of the friction table of supportFriction";
    const nTable = 50 "rows of the friction table";
    /// the table's rows counted from 0: its speeds are nTable - 1 equal steps up to v_max
    param k[nTable] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19,
                       20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37,
                       38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49];
    param v_table[nTable] = v_max*k/(nTable - 1) [m/s] "speeds of the friction table";

    // (1) a mass with Stribeck friction, driven by the sine force
    blocks.Sine sineForce(amplitude = 25, f = 0.25);
    translational.Force force(useSupport = false);
    translational.MassWithStopAndFriction stop1(L = 1, smax = 25, smin = -25, m = 1,
        F_prop = F_prop, F_Coulomb = F_Coulomb, F_Stribeck = F_Stribeck, fexp = fexp);
    force.f = sineForce.y;
    connect(force.flange, stop1.flange_a);
    init stop1.s = 0;
    init stop1.v = 0;

    // (2) the same with a mass and a table of the friction characteristic
    translational.Force force2(useSupport = false);
    translational.Mass mass(m = 1, L = 1);
    translational.SupportFriction supportFriction(nf = nTable, f_pos_v = v_table,
        f_pos_f = F_Coulomb + F_prop*v_table + F_Stribeck*exp(-fexp*v_table));
    force2.f = sineForce.y;
    connect(force2.flange, mass.flange_a);
    connect(mass.flange_b, supportFriction.flange_a);
    init mass.s = 0;
    init mass.v = 0;

    // (3) a mass thrown against its hard stop, between a compressed spring and friction
    translational.Fixed fixed2(s0 = -1.75);
    translational.Spring spring(s_rel0 = 1, c = 500);
    translational.MassWithStopAndFriction stop2(L = 1, smax = 0.9, smin = -0.9, m = 1,
        F_prop = 1, F_Coulomb = 3, F_Stribeck = 5, fexp = 2);
    connect(spring.flange_a, fixed2.flange);
    connect(spring.flange_b, stop2.flange_a);
    init stop2.s = 0;
    init stop2.v = -5;

    simulate {
        start = 0;
        stop = 5;
        output = 0.001;
        rtol = 1e-6;
        events = true;
        record = (mass.s, mass.v, stop1.s, stop1.v, stop2.s, stop2.v,
                  stop1.mode, stop1.startBackward, stop1.startForward,
                  stop2.mode, stop2.startBackward, stop2.startForward,
                  supportFriction.mode, supportFriction.startBackward,
                  supportFriction.startForward);
    }
}
