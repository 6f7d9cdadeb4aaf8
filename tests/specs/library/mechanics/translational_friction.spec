import translational;

/// The translational friction elements: masses pushed through a force sensor against
/// SupportFriction below and above its break-away force, one against a friction table that
/// grows with the speed, and a Brake that stops a sliding mass (one engaged from the start, one
/// engaged at 0.2 s, free before), watched by speed sensors.
component TranslationalFriction {
    // below the break-away force of 8 N: stuck; above it: sliding against 5 N
    translational.ForceStep push1(stepForce = 7);
    translational.ForceSensor sensor1;
    translational.Mass m1(m = 2);
    translational.SupportFriction stuck(f_pos_f = [5], peak = 1.6);
    translational.ForceStep push2(stepForce = 10);
    translational.Mass m2(m = 2);
    translational.SupportFriction sliding(f_pos_f = [5], peak = 1.6);
    // a table of two rows, 5 N at rest rising by 2 N per m/s, extrapolated beyond 1 m/s
    translational.ForceStep push3(stepForce = 20);
    translational.Mass m3(m = 1);
    translational.SupportFriction table(nf = 2, f_pos_v = [0, 1], f_pos_f = [5, 7]);
    // brakes: 10 N normal force and mu = 0.5 take 5 N
    translational.Mass m4(m = 1);
    translational.Brake brake1(fn_max = 10);
    translational.SpeedSensor speed1;
    translational.Mass m5(m = 1);
    translational.Brake brake2(fn_max = 10, useSupport = true);
    translational.Fixed ground;
    translational.SpeedSensor speed2;
    connect(push1.flange, sensor1.flange_a);
    connect(sensor1.flange_b, m1.flange_a);
    connect(m1.flange_b, stuck.flange_a);
    connect(push2.flange, m2.flange_a);
    connect(m2.flange_b, sliding.flange_a);
    connect(push3.flange, m3.flange_a);
    connect(m3.flange_b, table.flange_a);
    connect(m4.flange_b, brake1.flange_a, speed1.flange);
    brake1.f_normalized = 1;
    connect(m5.flange_b, brake2.flange_a, speed2.flange);
    connect(brake2.support, ground.flange);
    brake2.f_normalized = (if time < 0.2 then 0 else 1);
    init m1.s = 0;
    init m1.v = 0;
    init m2.s = 0;
    init m2.v = 0;
    init m3.s = 0;
    init m3.v = 0;
    init m4.s = 0;
    init m4.v = 3.07;
    init m5.s = 0;
    init m5.v = -1.93;
    simulate {
        stop = 1; output = 0.005;
        record = (m1.s, sensor1.f, stuck.mode, stuck.locked, stuck.f, m2.v, sliding.mode,
                  sliding.f, m3.v, table.f, speed1.v, brake1.mode, brake1.f, brake1.locked,
                  speed2.v, brake2.mode, brake2.free, brake2.f, brake2.startBackward);
    }
}
