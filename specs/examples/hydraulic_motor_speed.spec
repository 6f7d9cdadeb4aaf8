// A hydraulic motor's speed under a load step, its valve and motor parameterized from
// catalogue values (hydraulics' datasheet components):
// `polesynth run specs/examples/hydraulic_motor_speed.spec --display motor.w=rpm`.
import hydraulics;
import rotational;

/// A 4/3 proportional valve (10 l/min per edge at 5 bar, spool at 60 Hz) opened to half its
/// stroke at 0.1 s feeds a 10 cm^3/rev motor from a 150 bar supply; the motor turns an inertia
/// with a little viscous friction. Unloaded it runs up to about 29 rev/s, the valve's edges
/// dropping nearly all the supply; when a 10 N*m load comes on at 1 s, the motor needs 79 bar
/// across it, the edges see less, pass less, and the speed falls to about 21 rev/s: the open
/// loop speed of a valve-controlled motor droops with its load (no feedback corrects it).
component HydraulicMotorSpeed {
    hydraulics.PressureSource supply(p0 = 1.5e7);
    hydraulics.Tank tank;
    hydraulics.ProportionalValve43 valve(Q_nom = 1.667e-4, dp_nom = 5e5, f0 = 60, D = 0.8);
    hydraulics.Volume lineA(V = 2e-4, B = 1.4e9);
    hydraulics.Volume lineB(V = 2e-4, B = 1.4e9);
    hydraulics.FixedDisplacementMotor motor(D = 1e-5, eta_v = 0.95, eta_hm = 0.9);
    rotational.Inertia rotor(J = 0.01);
    rotational.Damper friction(d = 0.01);
    rotational.Fixed housing;
    rotational.TorqueStep load(stepTorque = -10, offsetTorque = 0, startTime = 1);
    connect(supply.port, valve.P);
    connect(tank.port, valve.T);
    connect(valve.A, lineA.port, motor.a);
    connect(valve.B, lineB.port, motor.b);
    connect(motor.flange, rotor.flange_a);
    connect(rotor.flange_b, friction.flange_a, load.flange);
    connect(friction.flange_b, housing.flange);
    valve.u = 0.5*step(time, 0.1);
    init rotor.phi = 0;
    init rotor.w = 0;
    simulate {
        stop = 2;
        output = 0.002;
        record = (motor.n, motor.dp, lineA.p, lineB.p, valve.x, valve.q_PA, load.tau);
    }
}
