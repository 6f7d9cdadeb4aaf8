import translational;

/// Modelica.Mechanics.Translational.Examples.Oscillator: two masses on springs, excited at
/// their resonance (sqrt(c/m) = 100 rad/s) by a sine force; the second is damped, the first is
/// not and its amplitude grows without bound.
component Oscillator {
    param f = 15.9155 [Hz] "frequency of the exciting force";
    translational.Mass mass1(m = 1, L = 1);
    translational.Spring spring1(s_rel0 = 1, c = 10000);
    translational.Fixed fixed1(s0 = 1);
    translational.Force force1;
    translational.Mass mass2(m = 1, L = 1);
    translational.Spring spring2(s_rel0 = 1, c = 10000);
    translational.Fixed fixed2(s0 = 1);
    translational.Force force2;
    translational.Damper damper1(d = 10);
    force1.f = sine(time, f, 0);
    force2.f = sine(time, f, 0);
    connect(force1.flange, mass1.flange_a);
    connect(mass1.flange_b, spring1.flange_a);
    connect(spring1.flange_b, fixed1.flange);
    connect(force2.flange, mass2.flange_a);
    connect(mass2.flange_b, spring2.flange_a, damper1.flange_a);
    connect(spring2.flange_b, damper1.flange_b, fixed2.flange);
    connect(force1.support, fixed1.flange);
    connect(force2.support, fixed2.flange);
    init mass1.s = -0.5;
    init mass1.v = 0;
    init mass2.s = -0.5;
    init mass2.v = 0;
    simulate {
        start = 0;
        stop = 1;
        output = 0.001;
        rtol = 1e-6;
        record = (damper1.s_rel, damper1.v_rel, mass1.s, mass1.v);
    }
}
