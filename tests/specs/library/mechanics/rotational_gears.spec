import rotational;
import translational;

/// A torsion spring written on the old name `Compliant` (kept as an alias of PartialCompliant).
component AliasTorsionSpring extends rotational.Compliant {
    param c = 400 [N*m/rad] "spring constant";
    tau = c*phi_rel;
}

/// The rotational gears and the stop: an IdealPlanetary with its sun and ring turned at given
/// speeds and its carrier measured; a pinion on a rack (IdealGearR2T) and a rolling wheel
/// (IdealRollingWheel) accelerate masses; an InertiaWithStopAndFriction is driven onto its upper
/// stop; the angle, acceleration, torque, power and relative sensors watch them; an inertia
/// oscillates on a torsion spring built on the old name `Compliant`.
component RotationalGears {
    param w_ring0 = 1 [rad/s] "speed of the ring at the start";
    param a_ring = 3 [rad/s^2] "angular acceleration of the ring";
    // planetary: sun at 3 rad/s, ring at 1 + 3*t rad/s, ratio 2: the carrier at (3 + 2*w_ring)/3
    rotational.Speed sunSpeed(exact = true);
    rotational.Speed ringSpeed(exact = true);
    rotational.IdealPlanetary planetary(ratio = 2);
    rotational.Inertia carrierLoad(J = 2);
    rotational.SpeedSensor carrierSpeed;
    rotational.RelSpeedSensor slip;
    rotational.RelAngleSensor twist;
    // a constant torque of 3 N*m through sensors to a pinion (10 rad/m) on a rack of 2 kg
    rotational.ConstantTorque motor(tau_constant = 3);
    rotational.TorqueSensor torqueSensor;
    rotational.PowerSensor powerSensor;
    rotational.MultiSensor multi;
    rotational.Inertia pinion(J = 0.01);
    rotational.IdealGearR2T rack(ratio = 10);
    translational.Mass carriage(m = 2);
    rotational.AngleSensor angle;
    rotational.AccSensor acc;
    // a wheel of 0.3 m driven by 6 N*m pushing a cart of 20 kg, the wheel's housing on a support
    rotational.TorqueStep wheelTorque(stepTorque = 6);
    rotational.IdealRollingWheel wheel(radius = 0.3, useSupportR = true);
    rotational.Fixed axle;
    translational.Mass cart(m = 20);
    // a stop: 30 N*m against 15 N*m of Coulomb friction, the stop 1 rad away
    rotational.TorqueStep push(stepTorque = 30, offsetTorque = 0, startTime = 0);
    rotational.InertiaWithStopAndFriction stop(J = 1, phi_max = 1, phi_min = -1,
                                               tau_prop = 0, tau_Coulomb = 15, tau_Stribeck = 0);
    connect(sunSpeed.flange, planetary.sun, slip.flange_a, twist.flange_a);
    connect(ringSpeed.flange, planetary.ring);
    connect(planetary.carrier, carrierLoad.flange_a, carrierSpeed.flange, slip.flange_b,
            twist.flange_b);
    sunSpeed.w_ref = 3;
    ringSpeed.w_ref = w_ring0 + a_ring*time;
    connect(motor.flange, torqueSensor.flange_a);
    connect(torqueSensor.flange_b, powerSensor.flange_a);
    connect(powerSensor.flange_b, multi.flange_a);
    connect(multi.flange_b, pinion.flange_a, angle.flange, acc.flange);
    connect(pinion.flange_b, rack.flangeR);
    connect(rack.flangeT, carriage.flange_a);
    connect(wheelTorque.flange, wheel.flangeR);
    connect(wheel.supportR, axle.flange);
    connect(wheel.flangeT, cart.flange_a);
    connect(push.flange, stop.flange_a);
    rotational.Fixed post;
    AliasTorsionSpring spring;
    rotational.Inertia bob(J = 1);
    connect(post.flange, spring.flange_a);
    connect(spring.flange_b, bob.flange_a);
    init pinion.phi = 0;
    init pinion.w = 0;
    init cart.s = 0;
    init cart.v = 0;
    init stop.phi = 0;
    init stop.w = 0;
    init bob.phi = 0.1;
    init bob.w = 0;
    simulate {
        stop = 1; output = 0.002;
        record = (carrierSpeed.w, carrierLoad.phi, slip.w_rel, twist.phi_rel, planetary.tau_sun,
                  planetary.tau_ring, pinion.w, carriage.s, carriage.v, angle.phi, acc.a,
                  torqueSensor.tau, powerSensor.power, multi.power, multi.w, multi.tau,
                  rack.f_flangeT, cart.v, wheel.tau_supportR, stop.phi, stop.w, stop.mode,
                  stop.stopped, stop.tau, bob.phi);
    }
}
