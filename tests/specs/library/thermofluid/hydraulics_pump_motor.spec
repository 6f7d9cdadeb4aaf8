import hydraulics;
import rotational;

/// A pump turned at 25 rev/s delivers from the tank into a 100 bar line; a motor fed by a
/// constant flow turns an inertia against a damper: it settles at the speed the flow gives
/// and the pressure drop the damper's torque needs.
component PumpMotor {
    rotational.ConstantSpeed drive(w_fixed = 2*pi*25);
    hydraulics.FixedDisplacementPump pump(D = 1e-5, eta_v = 0.95, eta_hm = 0.9);
    hydraulics.Tank tank;
    hydraulics.PressureSource line(p0 = 1e7);
    connect(drive.flange, pump.flange);
    connect(tank.port, pump.a);
    connect(pump.b, line.port);

    hydraulics.FlowSource supply(Q = 2e-4);
    hydraulics.Volume inlet(V = 1e-4, B = 1.4e9);
    hydraulics.FixedDisplacementMotor motor(D = 1e-5, eta_v = 0.95, eta_hm = 0.9);
    hydraulics.Tank tank2;
    rotational.Inertia load(J = 0.002);
    rotational.Damper friction(d = 0.05);
    rotational.Fixed housing;
    connect(supply.port, inlet.port, motor.a);
    connect(motor.b, tank2.port);
    connect(motor.flange, load.flange_a);
    connect(load.flange_b, friction.flange_a);
    connect(friction.flange_b, housing.flange);
    init load.phi = 0;
    init load.w = 0;

    simulate {
        stop = 2;
        output = 0.002;
        record = (pump.Q, pump.q_b, pump.tau, pump.n, drive.tau_flange, motor.n, motor.w, motor.dp,
                  motor.tau_m, motor.q_a, inlet.p);
    }
}
