import rotational;
import thermal;

/// The rotational friction elements: a Brake stops a spinning inertia and turns its kinetic
/// energy into the heat of a capacitor on its heat port, another holds an inertia below its
/// break-away torque; a Clutch couples a spinning inertia to one at rest until they turn
/// together; a OneWayClutch lets a load run free while it is faster than the driver, and
/// drives it once the driver has caught up.
component RotationalFriction {
    // brake: mu = 0.5, cgeo = 0.1 m, fn_max = 40 N: 2 N*m
    rotational.Inertia disk(J = 0.5);
    rotational.Brake brake(fn_max = 40, cgeo = 0.1, useHeatPort = true);
    thermal.HeatCapacitor heat(C = 10);
    rotational.SpeedSensor speed;
    // a brake of 2 N*m (peak 1.5: 3 N*m at rest) holding against 2.5 N*m
    rotational.Inertia held(J = 0.5);
    rotational.Brake holding(fn_max = 40, cgeo = 0.1, peak = 1.5);
    rotational.TorqueStep load(stepTorque = 2.5);
    // clutch: 3 N*m between inertias of 1 and 3 kg*m^2
    rotational.Inertia j1(J = 1);
    rotational.Clutch clutch(fn_max = 60, cgeo = 0.1);
    rotational.Inertia j2(J = 3);
    // one-way clutch between a driver (2 N*m) and a load at 2 rad/s, 1 kg*m^2 each, its clutch
    // disengaged
    rotational.TorqueStep drive(stepTorque = 2);
    rotational.Inertia driver(J = 1);
    rotational.OneWayClutch freewheel;
    rotational.Inertia driven(J = 1);
    connect(disk.flange_b, brake.flange_a, speed.flange);
    connect(brake.heatPort, heat.port);
    brake.f_normalized = 1;
    connect(load.flange, held.flange_a);
    connect(held.flange_b, holding.flange_a);
    holding.f_normalized = 1;
    connect(j1.flange_b, clutch.flange_a);
    connect(clutch.flange_b, j2.flange_a);
    clutch.f_normalized = 1;
    connect(drive.flange, driver.flange_a);
    connect(driver.flange_b, freewheel.flange_a);
    connect(freewheel.flange_b, driven.flange_a);
    freewheel.f_normalized = 0;
    init disk.phi = 0;
    init disk.w = 10;
    init heat.T = 300;
    init held.phi = 0;
    init held.w = 0;
    init j1.phi = 0;
    init j1.w = 8;
    init j2.phi = 0;
    init j2.w = 0;
    init driver.phi = 0;
    init driver.w = 0;
    init driven.phi = 0;
    init driven.w = 2;
    simulate {
        stop = 3; output = 0.01;
        record = (speed.w, brake.mode, brake.tau, brake.lossPower, heat.T, held.phi,
                  holding.mode, holding.tau, j1.w, j2.w, clutch.mode, clutch.tau,
                  driver.w, driven.w, freewheel.mode, freewheel.stuck, freewheel.tau);
    }
}
