import translational;

/// The translational sources: Position (exact and filtered), Speed, Accelerate, ConstantForce,
/// ForceStep and Force2 each move a mass or a flange, and the speed-dependent forces are read at
/// a flange moved at a prescribed speed through the sensors.
component TranslationalSources {
    param w = 3 [rad/s] "angular frequency of the exact position";
    // exact position: the flange follows s_ref; filtered: a second-order lag of it
    translational.Position exact(exact = true);
    translational.Mass m1(m = 1);
    translational.Position filtered(f_crit = 5);
    translational.Mass m2(m = 1);
    // a speed, an acceleration
    translational.Speed speed(f_crit = 20);
    translational.Mass m3(m = 1);
    translational.Accelerate acc;
    translational.Mass m4(m = 1);
    // forces on free masses: a constant force, a step, and a pair of forces between two masses
    translational.ConstantForce constant(f_constant = 3);
    translational.Mass m5(m = 2);
    translational.ForceStep fstep(stepForce = 4, offsetForce = 1, startTime = 0.5);
    translational.Mass m6(m = 1);
    translational.Force2 pair;
    translational.Mass m7(m = 1);
    translational.Mass m8(m = 3);
    translational.Force pushed(useSupport = false);
    translational.Mass m9(m = 4);
    translational.ConstantSpeed cspeed(v_fixed = 0.7);
    // speed-dependent forces at a flange moved at v = 2*time - 1
    translational.Speed drive(exact = true);
    translational.MultiSensor multi;
    translational.ForceSensor fsensor;
    translational.PowerSensor power;
    translational.LinearSpeedDependentForce linear(f_nominal = 2, v_nominal = 0.5);
    translational.LinearSpeedDependentForce linear2(f_nominal = 2, v_nominal = 0.5, ForceDirection = false);
    translational.QuadraticSpeedDependentForce quad(f_nominal = 3, v_nominal = 2);
    translational.QuadraticSpeedDependentForce quad2(f_nominal = 3, v_nominal = 2, ForceDirection = false);
    translational.SignForce sgnExp(f_nominal = 1, v0 = 0.1);
    translational.SignForce sgnSine(f_nominal = 1, v0 = 0.1, reg = 2);
    translational.SignForce sgnLin(f_nominal = 1, v0 = 0.1, reg = 3);
    translational.SignForce sgnCos(f_nominal = 1, v0 = 0.1, reg = 4);
    connect(exact.flange, m1.flange_a);
    exact.s_ref = 0.5*sin(w*time);
    connect(filtered.flange, m2.flange_a);
    filtered.s_ref = (if time < 0.2 then 0 else 1);
    connect(speed.flange, m3.flange_a);
    speed.v_ref = (if time < 0.2 then 0 else 2);
    connect(acc.flange, m4.flange_a);
    acc.a_ref = 3*time;
    connect(constant.flange, m5.flange_a);
    connect(fstep.flange, m6.flange_a);
    connect(pair.flange_a, m7.flange_b);
    connect(pair.flange_b, m8.flange_a);
    pair.f = -6;
    connect(pushed.flange, m9.flange_a);
    pushed.f = 8;
    connect(drive.flange, multi.flange_a);
    connect(multi.flange_b, fsensor.flange_a);
    connect(fsensor.flange_b, power.flange_a);
    connect(power.flange_b, linear.flange, linear2.flange, quad.flange, quad2.flange,
            sgnExp.flange, sgnSine.flange, sgnLin.flange, sgnCos.flange);
    drive.v_ref = 2*time - 1;
    init m2.v = 0;
    init m5.s = 0;
    init m5.v = 0;
    init m6.s = 0;
    init m6.v = 0;
    init m7.s = 0;
    init m7.v = 0;
    init m8.s = 0;
    init m8.v = 0;
    init m9.s = 0;
    init m9.v = 0;
    simulate {
        stop = 1; output = 0.01;
        record = (m1.s, m1.v, exact.v, m2.s, filtered.v, m3.s, m3.v, m4.s, m4.v, acc.a, m5.s, m6.v, m7.s, m8.s,
                  m9.s, cspeed.s, cspeed.v, drive.v, linear.f, linear2.f, quad.f, quad2.f,
                  sgnExp.f, sgnSine.f, sgnLin.f, sgnCos.f, multi.f, multi.v, multi.power,
                  fsensor.f, power.power);
    }
}
