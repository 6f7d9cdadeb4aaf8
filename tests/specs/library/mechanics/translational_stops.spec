import translational;

/// A linear spring written on the old name `Compliant` (kept as an alias of PartialCompliant).
component AliasSpring extends translational.Compliant {
    param c = 100 [N/m] "spring constant";
    f = c*s_rel;
}

/// MassWithStopAndFriction (Coulomb friction only) pushed onto its upper stop, and one thrown
/// onto its lower stop; one held below its break-away force and one sliding against the Stribeck
/// characteristic; a mass thrown into an ElastoGap, and two masses joined by a Rod, watched by
/// the relative and acceleration sensors; a mass oscillates on a spring built on the old name
/// `Compliant`.
component TranslationalStops {
    // Coulomb friction only (5 N): pushed by 20 N; thrown backward at 4 m/s
    translational.MassWithStopAndFriction stop(m = 1, L = 0.2, smin = -1, smax = 1,
                                               F_prop = 0, F_Stribeck = 0);
    translational.MassWithStopAndFriction back(m = 1, L = 0.2, smin = -1, smax = 1,
                                               F_prop = 0, F_Stribeck = 0);
    translational.Fixed anchor;
    translational.Force2 push;
    // the defaults: 1 N*s/m, 5 N Coulomb, 10 N Stribeck, 2 s/m; 12 N hold, 20 N slide
    translational.MassWithStopAndFriction held(L = 0.2);
    translational.ConstantForce push12(f_constant = 12);
    translational.MassWithStopAndFriction stribeck(L = 0.2);
    translational.ConstantForce push20(f_constant = 20);
    // a mass thrown at 1 m/s into a gap 0.1 m away, spring 1e4 N/m, undamped and damped
    translational.Fixed wall;
    translational.ElastoGap gap(c = 1e4, d = 0);
    translational.Mass ball(m = 1);
    translational.RelPositionSensor relPos;
    translational.RelSpeedSensor relSpeed;
    translational.Fixed wall2;
    translational.ElastoGap dgap(c = 1e4, d = 50);
    translational.Mass ball2(m = 1);
    // two masses joined by a rod, pushed by 6 N
    translational.ForceStep push6(stepForce = 6);
    translational.Mass ma(m = 1);
    translational.Rod rod(L = 0.5);
    translational.Mass mb(m = 2);
    translational.AccSensor acc;
    translational.SpeedSensor speed;
    connect(anchor.flange, push.flange_a);
    connect(push.flange_b, stop.flange_a);
    translational.Fixed post;
    AliasSpring spring;
    translational.Mass bob(m = 1);
    connect(post.flange, spring.flange_a);
    connect(spring.flange_b, bob.flange_a);
    push.f = 20;
    connect(push12.flange, held.flange_a);
    connect(push20.flange, stribeck.flange_a);
    connect(wall.flange, gap.flange_a, relPos.flange_a, relSpeed.flange_a);
    connect(gap.flange_b, ball.flange_a, relPos.flange_b, relSpeed.flange_b);
    connect(wall2.flange, dgap.flange_a);
    connect(dgap.flange_b, ball2.flange_a);
    connect(push6.flange, ma.flange_a);
    connect(ma.flange_b, rod.flange_a);
    connect(rod.flange_b, mb.flange_a, acc.flange, speed.flange);
    init stop.s = 0;
    init stop.v = 0;
    init back.s = 0;
    init back.v = -4;
    init held.s = 0;
    init held.v = 0;
    init stribeck.s = 0;
    init stribeck.v = 0;
    init ball.s = 0.1;
    init ball.v = -1;
    init ball2.s = 0.1;
    init ball2.v = -1;
    init ma.s = 0;
    init ma.v = 0;
    init bob.s = 0.1;
    init bob.v = 0;
    simulate {
        stop = 1; output = 0.002;
        record = (stop.s, stop.v, stop.mode, stop.stopped, stop.f, back.s, back.v, back.mode,
                  back.stopped, back.f, held.s, held.mode, held.f,
                  stribeck.v, stribeck.f, stribeck.mode, ball.s, ball.v, gap.f, gap.contact,
                  relPos.s_rel, relSpeed.v_rel, ball2.v, dgap.f, ma.s, mb.s, acc.a, speed.v,
                  rod.f_a, bob.s);
    }
}
