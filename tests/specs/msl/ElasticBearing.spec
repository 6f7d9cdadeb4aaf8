import rotational;

/// Modelica.Blocks.Sources.Ramp: `offset` before `startTime`, rising by `height` during
/// `duration`, then held.
component Ramp {
    param height = 1 "height of the ramp";
    param duration = 2 [s] "duration of the ramp";
    param offset = 0 "offset of the output";
    param startTime = 0 [s] "output = offset for time < startTime";
    var y "output";
    y = offset + height*ramp(time, startTime, startTime + duration);
}

/// Modelica.Mechanics.Rotational.Sensors.MultiSensor: between two rigidly joined flanges,
/// the torque from a to b, the power through flange a and the absolute speed of flange a.
component MultiSensor {
    var phi_a [rad], tau_a [N*m], phi_b [rad], tau_b [N*m],
        power [W] "power in flange a", w [rad/s] "absolute speed of flange a",
        tau [N*m] "torque in flange a and flange b (tau = flange_a.tau = -flange_b.tau)";
    pole flange_a = (phi_a, flow tau_a);
    pole flange_b = (phi_b, flow tau_b);
    0 = tau_a + tau_b;
    phi_a = phi_b;
    w = der(phi_a);
    tau = tau_a;
    power = tau*w;
}

/// Modelica.Mechanics.Rotational.Examples.ElasticBearing: a torque ramp drives a shaft
/// through a gear whose housing is not fixed but held by a spring-damper, so the housing
/// swings; an elastic shaft leads to the load.
component ElasticBearing {
    rotational.Inertia shaft(J = 1);
    rotational.Inertia load(J = 50);
    rotational.Spring spring(c = 1e3);
    rotational.Fixed fixed;
    rotational.SpringDamper springDamper(c = 1e5, d = 5);
    rotational.Torque torque;
    Ramp ramp(duration = 5, height = 100);
    rotational.IdealGear idealGear(ratio = 3);
    rotational.Inertia housing(J = 5);
    MultiSensor multiSensor;
    connect(torque.flange, shaft.flange_a);
    connect(spring.flange_b, load.flange_a);
    connect(springDamper.flange_a, fixed.flange);
    connect(shaft.flange_b, idealGear.flange_a);
    connect(idealGear.flange_b, spring.flange_a);
    connect(idealGear.support, housing.flange_b);
    torque.tau = ramp.y;
    connect(fixed.flange, torque.support);
    connect(housing.flange_a, multiSensor.flange_b);
    connect(multiSensor.flange_a, springDamper.flange_b);
    init shaft.phi = 0;
    init shaft.w = 0;
    init load.w = 0;
    initial {
        spring.phi_rel = 0;
        springDamper.phi_rel = 0;
        springDamper.w_rel = 0;
    }
    simulate {
        start = 0;
        stop = 10;
        output = 0.01;
        rtol = 1e-6;
        record = (housing.w, shaft.w, load.w);
    }
}
