// One-dimensional rotational mechanics: flanges carry the angle and, as a flow, the torque
// that enters the component there.

package rotational;

/// A rigid inertia between two flanges, `J*der(w) = flange_a.tau + flange_b.tau`.
component Inertia {
    param J = 1 [kg*m^2] "moment of inertia";
    var phi [rad] "angle", w [rad/s] "angular velocity", a [rad/s^2] "angular acceleration",
        phi_a [rad], tau_a [N*m] "torque into flange a", phi_b [rad],
        tau_b [N*m] "torque into flange b";
    pole flange_a = (phi_a, flow tau_a);
    pole flange_b = (phi_b, flow tau_b);
    phi = phi_a;
    phi = phi_b;
    w = der(phi);
    a = der(w);
    J*a = tau_a + tau_b;
}

/// An ideal gear without inertia, housed in `support`: `phi_a = ratio*phi_b` relative to the
/// support, and no power lost.
component IdealGear {
    param ratio = 1 "transmission ratio, flange_a to flange_b";
    var phi_a [rad] "angle of flange a", tau_a [N*m], phi_b [rad] "angle of flange b",
        tau_b [N*m], phi_s [rad] "angle of the support", tau_s [N*m] "torque into the support";
    pole flange_a = (phi_a, flow tau_a);
    pole flange_b = (phi_b, flow tau_b);
    pole support = (phi_s, flow tau_s);
    phi_a - phi_s = ratio*(phi_b - phi_s);
    0 = ratio*tau_a + tau_b;
    tau_s = -tau_a - tau_b;
}

/// Two flanges joined by a compliant element (Modelica's PartialCompliant): the relative angle
/// and one torque, `tau` into flange b and out of flange a. Spring and Damper extend it.
component Compliant {
    var phi_rel [rad] "relative angle, flange_b - flange_a", tau [N*m] "torque in the element",
        phi_a [rad], tau_a [N*m], phi_b [rad], tau_b [N*m];
    pole flange_a = (phi_a, flow tau_a);
    pole flange_b = (phi_b, flow tau_b);
    phi_rel = phi_b - phi_a;
    tau_b = tau;
    tau_a = -tau;
}

/// A linear spring: `tau = c*(phi_rel - phi_rel0)`.
component Spring extends Compliant {
    param c = 1e5 [N*m/rad] "spring constant";
    param phi_rel0 = 0 [rad] "angle at rest";
    tau = c*(phi_rel - phi_rel0);
}

/// A linear damper: `tau = d*w_rel`; its relative angle is preferred as a state, as in the
/// Modelica library.
component Damper extends Compliant {
    param d = 0 [N*m*s/rad] "damping constant";
    var w_rel [rad/s] "relative speed";
    state phi_rel;
    w_rel = der(phi_rel);
    tau = d*w_rel;
}

/// A flange fixed in the housing at the angle `phi0`.
component Fixed {
    param phi0 = 0 [rad] "angle of the flange";
    var phi [rad], tau [N*m] "torque into the housing";
    pole flange = (phi, flow tau);
    phi = phi0;
}

/// A torque source: `tau` drives the flange, the support takes the reaction.
component Torque {
    var tau [N*m] "driving torque, the input", phi [rad], tau_flange [N*m], phi_s [rad],
        tau_s [N*m];
    pole flange = (phi, flow tau_flange);
    pole support = (phi_s, flow tau_s);
    tau_flange = -tau;
    tau_s = tau;
}

/// A torque step without support: `offsetTorque` before `startTime`, then
/// `offsetTorque + stepTorque`, driving the flange (the housing takes the reaction).
component TorqueStep {
    param stepTorque = 1 [N*m] "height of the step";
    param offsetTorque = 0 [N*m] "torque before the step";
    param startTime = 0 [s] "time of the step";
    var tau [N*m] "driving torque", phi [rad], tau_flange [N*m];
    pole flange = (phi, flow tau_flange);
    tau = offsetTorque + stepTorque*step(time, startTime);
    tau_flange = -tau;
}

/// A spring and a damper in parallel: `tau = c*(phi_rel - phi_rel0) + d*w_rel`.
component SpringDamper extends Compliant {
    param c = 1e5 [N*m/rad] "spring constant";
    param d = 0 [N*m*s/rad] "damping constant";
    param phi_rel0 = 0 [rad] "angle at rest";
    var w_rel [rad/s] "relative speed";
    state phi_rel;
    w_rel = der(phi_rel);
    tau = c*(phi_rel - phi_rel0) + d*w_rel;
}

/// A spring-damper with backlash: no torque while `|phi_rel - phi_rel0| < b/2`, a spring and
/// a damper on contact; the damping never pulls the flanges together. Contacts are events.
component ElastoBacklash extends Compliant {
    param c = 1e5 [N*m/rad] "contact stiffness";
    param d = 0 [N*m*s/rad] "contact damping";
    param b = 0 [rad] "total backlash";
    param phi_rel0 = 0 [rad] "relative angle at the middle of the backlash";
    var w_rel [rad/s] "relative speed", gap [rad] "penetration beyond the backlash",
        tauc [N*m] "spring and damping torque on contact";
    state phi_rel;
    w_rel = der(phi_rel);
    gap = (if phi_rel - phi_rel0 > b/2 then phi_rel - phi_rel0 - b/2
           else if phi_rel - phi_rel0 < -b/2 then phi_rel - phi_rel0 + b/2 else 0);
    tauc = c*gap + d*w_rel;
    tau = (if gap > 0 then max(tauc, 0) else if gap < 0 then min(tauc, 0) else 0);
}

/// An angle and speed sensor: no torque.
component SpeedSensor {
    var phi [rad] "angle", w [rad/s] "angular velocity, the output", tau [N*m];
    pole flange = (phi, flow tau);
    w = der(phi);
    tau = 0;
}

/// Coulomb friction with stiction in a bearing, between a flange and the housing: sliding, the
/// torque `tau_coulomb` opposes the rotation; stuck, the flange is held by a stiff contact at
/// the angle where it stuck, until the torque it takes exceeds the break-away torque
/// `tau_stiction`. Sticking (the speed reversing) and breaking away are events.
component BearingFriction {
    param tau_coulomb = 1 [N*m] "sliding friction torque";
    param tau_stiction = 1.2 [N*m] "break-away torque";
    param c_stick = 1e5 [N*m/rad] "stiffness of the stuck contact";
    param d_stick = 1e3 [N*m*s/rad] "damping of the stuck contact (at least 2*sqrt(c_stick*J) for the inertia J it holds)";
    param w_small = 1e-6 [rad/s] "speed the flange must exceed once before it can stick again";
    param phi0 = 0 [rad] "angle of the flange at the start, stuck";
    var phi [rad] "angle of the flange", w [rad/s] "speed of the flange",
        tau [N*m] "torque the friction takes, against the rotation", tau_flange [N*m];
    discrete mode = 0 [1] "0: stuck, 1: sliding forward, -1: sliding backward";
    discrete armed = 0 [1] "1 once the sliding speed has exceeded w_small";
    discrete phi_stuck = phi0 [rad] "where it stuck";
    pole flange = (phi, flow tau_flange);
    tau_flange = tau;
    w = der(phi);
    tau = (if mode == 0 then c_stick*(phi - phi_stuck) + d_stick*w else mode*tau_coulomb);
    when mode == 0 and tau > tau_stiction { mode := 1; armed := 0; }
    when mode == 0 and tau < -tau_stiction { mode := -1; armed := 0; }
    when mode != 0 and mode*w > w_small { armed := 1; }
    when armed == 1 and mode*w < 0 {
        mode := 0;
        armed := 0;
        phi_stuck := phi;
    }
}
