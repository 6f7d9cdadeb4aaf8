import rotational;

/// Modelica.Mechanics.Rotational.Examples.First: a motor inertia driven by a sine torque turns,
/// through an ideal gear, a load over an elastic shaft; a damper in the gear's bearing. Written
/// as the Modelica original: the gear binds the motor's angle to the gear's, and the planner
/// reduces the index.
component First {
    param amplitude = 10 [N*m] "amplitude of the driving torque";
    param f = 5 [Hz] "frequency of the driving torque";
    param Jmotor = 0.1 [kg*m^2] "motor inertia";
    param Jload = 2 [kg*m^2] "load inertia";
    param ratio = 10 "gear ratio";
    param damping = 10 [N*m*s/rad] "damping in the bearing of the gear";
    rotational.Fixed fixed;
    rotational.Torque torque;
    rotational.Inertia inertia1(J = Jmotor);
    rotational.IdealGear idealGear(ratio = ratio);
    rotational.Inertia inertia2(J = 2);
    rotational.Spring spring(c = 1e4);
    rotational.Inertia inertia3(J = Jload);
    rotational.Damper damper(d = damping);
    torque.tau = amplitude*sine(time, f, 0);
    connect(torque.flange, inertia1.flange_a);
    connect(inertia1.flange_b, idealGear.flange_a);
    connect(idealGear.flange_b, inertia2.flange_a);
    connect(inertia2.flange_b, spring.flange_a);
    connect(spring.flange_b, inertia3.flange_a);
    connect(damper.flange_a, inertia2.flange_b);
    connect(damper.flange_b, fixed.flange);
    connect(fixed.flange, idealGear.support, torque.support);
    init inertia2.phi = 0;
    init inertia2.w = 0;
    init inertia3.w = 0;
    initial { spring.phi_rel = 0; }
    simulate {
        start = 0;
        stop = 1;
        output = 0.001;
        rtol = 1e-6;
        record = (damper.phi_rel, damper.w_rel, inertia3.phi, inertia3.w);
    }
}
