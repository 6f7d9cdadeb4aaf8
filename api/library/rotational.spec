// One-dimensional rotational mechanics: flanges carry the angle and, as a flow, the torque
// that enters the component there.

package rotational;

/// A rigid inertia between two flanges, `J*der(w) = flange_a.tau + flange_b.tau`.
component Inertia {
    param J = 1 [kg*m^2] "moment of inertia";
    var phi [rad] "angle", w [rad/s] "angular velocity", a [rad/s^2] "angular acceleration",
        phi_a [rad], tau_a [N*m] "torque into flange a", phi_b [rad],
        tau_b [N*m] "torque into flange b";
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    phi = phi_a;
    phi = phi_b;
    w = der(phi);
    a = der(w);
    J*a = tau_a + tau_b;
}

/// An ideal gear without inertia (the MSL's IdealGear), housed in `support`: `phi_a =
/// ratio*phi_b` relative to the support, `0 = ratio*flange_a.tau + flange_b.tau`, no power lost;
/// with `useSupport = false` the support is grounded at 0 (the MSL's default is false; here it
/// is true, as the models written before it was an option expect).
component IdealGear {
    const Boolean useSupport = true "= true, if the support flange is used, otherwise it is grounded at 0";
    param ratio = 1 "transmission ratio, flange_a to flange_b";
    var phi_a [rad] "angle of flange a", tau_a [N*m], phi_b [rad] "angle of flange b",
        tau_b [N*m], phi_s [rad] "angle of the support", tau_s [N*m] "torque into the support";
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    pole support = (phi_s, flow tau_s) at bottom;
    phi_a - phi_s = ratio*(phi_b - phi_s);
    0 = ratio*tau_a + tau_b;
    0 = if useSupport then tau_s + tau_a + tau_b else phi_s;
}

/// Two flanges joined by a compliant element (Modelica's PartialCompliant): the relative angle
/// and one torque, `tau` into flange b and out of flange a. Spring and Damper extend it.
component PartialCompliant {
    var phi_rel [rad] "relative angle, flange_b - flange_a", tau [N*m] "torque in the element",
        phi_a [rad], tau_a [N*m], phi_b [rad], tau_b [N*m];
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    phi_rel = phi_b - phi_a;
    tau_b = tau;
    tau_a = -tau;
}

/// The old name of `PartialCompliant`, kept for one release.
component Compliant extends PartialCompliant { }

/// A linear spring: `tau = c*(phi_rel - phi_rel0)`.
component Spring extends PartialCompliant {
    param c = 1e5 [N*m/rad] "spring constant";
    param phi_rel0 = 0 [rad] "angle at rest";
    tau = c*(phi_rel - phi_rel0);
}

/// A linear damper: `tau = d*w_rel`; its relative angle is preferred as a state, as in the
/// Modelica library.
component Damper extends PartialCompliant {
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

/// A torque source (the MSL's Sources.Torque): the input `tau` drives the flange, `flange.tau =
/// -tau`, and the support takes the reaction; with `useSupport = false` the support is grounded
/// at 0 (the MSL's default is false; here it is true, as the models written before it was an
/// option expect).
component Torque {
    const Boolean useSupport = true "= true, if the support flange is used, otherwise it is grounded at 0";
    var tau [N*m] "driving torque, the input", phi [rad] "angle of the flange", tau_flange [N*m],
        phi_s [rad] "angle of the support", tau_s [N*m] "torque into the support";
    pole flange = (phi, flow tau_flange) at right;
    pole support = (phi_s, flow tau_s) at bottom;
    tau_flange = -tau;
    0 = if useSupport then tau_s - tau else phi_s;
}

/// A torque step (the MSL's TorqueStep): `offsetTorque` before `startTime`, then `offsetTorque
/// + stepTorque`, driving the flange; the support takes the reaction where `useSupport`, and is
/// otherwise grounded at 0.
component TorqueStep extends PartialTorque {
    param stepTorque = 1 [N*m] "height of the step (if negative, a load)";
    param offsetTorque = 0 [N*m] "torque before the step";
    param startTime = 0 [s] "time of the step";
    var tau [N*m] "accelerating torque at the flange (= -flange.tau)";
    tau = -tau_flange;
    tau = offsetTorque + (if time < startTime then 0 else stepTorque);
}

/// A spring and a damper in parallel: `tau = c*(phi_rel - phi_rel0) + d*w_rel`.
component SpringDamper extends PartialCompliant {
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
component ElastoBacklash extends PartialCompliant {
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
    pole flange = (phi, flow tau) at left;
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

/// Two flanges joined by a compliant element whose relative angle and speed are the preferred
/// states (the MSL's PartialCompliantWithRelativeStates): `phi_rel`, `w_rel = der(phi_rel)`,
/// `a_rel = der(w_rel)` and one torque, `tau` into flange b and out of flange a.
component PartialCompliantWithRelativeStates {
    var phi_rel [rad] "relative rotation angle (= flange_b.phi - flange_a.phi)",
        w_rel [rad/s] "relative angular velocity (= der(phi_rel))",
        a_rel [rad/s^2] "relative angular acceleration (= der(w_rel))",
        tau [N*m] "torque between the flanges (= flange_b.tau)",
        phi_a [rad] "angle of flange a", tau_a [N*m] "torque into flange a",
        phi_b [rad] "angle of flange b", tau_b [N*m] "torque into flange b";
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    state phi_rel, w_rel;
    phi_rel = phi_b - phi_a;
    w_rel = der(phi_rel);
    a_rel = der(w_rel);
    tau_b = tau;
    tau_a = -tau;
}

/// The state machine of Coulomb friction with stiction (the MSL's rotational PartialFriction),
/// the base of Brake and Clutch: `mode` is -1 sliding backward, 0 stuck, 1 sliding forward (2
/// not active, 3 unknown before the start), from discrete equations on `pre(mode)`;
/// `startForward` and `startBackward` hold while a stuck element starts to slide, `locked`
/// while it holds. Locked, `a_relfric = 0` and the friction torque is the path parameter `sa`
/// (in N*m); sliding, `a_relfric = sa -+ tau0_max` and the torque follows the characteristic of
/// the element. The losses `lossPower` leave through `heatPort` where `useHeatPort`.
component PartialFriction {
    param w_small = 1.0e10 [rad/s] "relative angular velocity near to zero if jumps due to a reinit of the velocity can occur";
    const Boolean useHeatPort = false "= true, if the losses leave through heatPort, otherwise the port is unused (held at 293.15 K)";
    const Integer Unknown = 3 "value of mode is not known";
    const Integer Free = 2 "element is not active";
    const Integer Forward = 1 "w_relfric > 0 (forward sliding)";
    const Integer Stuck = 0 "w_relfric = 0 (forward sliding, locked or backward sliding)";
    const Integer Backward = -1 "w_relfric < 0 (backward sliding)";
    const unitAngularAcceleration = 1 [rad/s^2];
    const unitTorque = 1 [N*m];
    var w_relfric [rad/s] "relative angular velocity between the frictional surfaces",
        a_relfric [rad/s^2] "relative angular acceleration between the frictional surfaces",
        tau0 [N*m] "friction torque for w_relfric = 0 and forward sliding",
        tau0_max [N*m] "maximum friction torque for w_relfric = 0 and locked",
        sa [1] "path parameter of the friction characteristic tau = f(a_relfric)",
        lossPower [W] "power turned into heat", heatPort_T [K] "temperature of the heat port",
        heatPort_Q [W] "heat flow into the heat port";
    discrete Boolean free [1] "= true, if the frictional element is not active";
    discrete Boolean startForward [1] "= true, if w_relfric = 0 and start of forward sliding";
    discrete Boolean startBackward [1] "= true, if w_relfric = 0 and start of backward sliding";
    discrete Boolean locked [1] "= true, if w_relfric = 0 and not sliding";
    discrete Integer mode = Unknown [1] "mode of friction (-1: backward sliding, 0: stuck, 1: forward sliding, 2: inactive, 3: unknown)";
    pole heatPort = (heatPort_T, flow heatPort_Q) at bottom;
    // the MSL's `initial()` here is `pre(mode) == Unknown`, true in the first round of the
    // start only: no flag stays set from the start until the first event
    startForward = pre(mode) == Stuck and (sa > tau0_max/unitTorque or pre(startForward)
                   and sa > tau0/unitTorque) or pre(mode) == Backward and w_relfric > w_small
                   or pre(mode) == Unknown and w_relfric > 0;
    startBackward = pre(mode) == Stuck and (sa < -tau0_max/unitTorque or pre(startBackward)
                    and sa < -tau0/unitTorque) or pre(mode) == Forward and w_relfric < -w_small
                    or pre(mode) == Unknown and w_relfric < 0;
    locked = not free and not (pre(mode) == Forward or startForward or pre(mode) == Backward
                               or startBackward);
    // `locked` as of the present mode, for the continuous equations: a round of the event
    // iteration then holds a stuck element (no start flag) at once, and never mixes the mode
    // it leaves with the branch of another
    fn lockedNow() = not free and not (pre(mode) == Forward or startForward
                                       or pre(mode) == Backward or startBackward);
    a_relfric/unitAngularAcceleration = (if lockedNow() then 0 else if free then sa
        else if startForward then sa - tau0_max/unitTorque
        else if startBackward then sa + tau0_max/unitTorque
        else if pre(mode) == Forward then sa - tau0_max/unitTorque
        else if pre(mode) == Backward then sa + tau0_max/unitTorque
        else sa - sign(w_relfric)*tau0_max/unitTorque);
    mode = (if free then Free
            else if (pre(mode) == Forward or pre(mode) == Free or startForward) and w_relfric > 0
                 then Forward
            else if (pre(mode) == Backward or pre(mode) == Free or startBackward)
                    and w_relfric < 0 then Backward
            else Stuck);
    0 = if useHeatPort then heatPort_Q + lossPower else heatPort_T - 293.15;
}

/// A brake (the MSL's rotational Brake, a PartialFriction): Coulomb friction between the rigidly
/// joined flanges and the support, pressed by the normal force `f_n = fn_max*f_normalized` (the
/// MSL's `fn`; `fn` is a keyword here) and active while `f_n > 0`; sliding, `tau =
/// mu*cgeo*f_n` with `mu` from the table `mu_pos` at the speed (its columns `mu_pos_w`,
/// `mu_pos_mu`, linear between the rows and extrapolated from the last two), stuck up to `peak`
/// times the torque at rest.
component Brake extends PartialFriction {
    const nmu = 1 "rows of the table mu_pos";
    param mu_pos_w[nmu] = [0] [rad/s] "mu_pos[:, 1]: the angular velocities, >= 0 and increasing";
    param mu_pos_mu[nmu] = [0.5] [1] "mu_pos[:, 2]: the positive sliding friction coefficient at each";
    param peak = 1 [1] "peak for the maximum value of mu at w == 0 (mu0_max = peak*mu_pos[1, 2])";
    param cgeo = 1 [m] "geometry constant containing the friction distribution assumption (an effective radius)";
    param fn_max = 1 [N] "maximum normal force";
    const Boolean useSupport = false "= true, if the support flange is used, otherwise it is grounded at 0";
    var phi [rad] "angle of the shaft flanges relative to the support",
        tau [N*m] "brake friction torque",
        w [rad/s] "absolute angular velocity of flange_a and flange_b",
        a [rad/s^2] "absolute angular acceleration of flange_a and flange_b",
        mu [1] "friction coefficient", mu0 [1] "friction coefficient for w = 0 and forward sliding",
        f_n [N] "normal force (= fn_max*f_normalized)",
        f_normalized [1] "normalized force signal 0..1, the input (the brake is active if > 0)",
        phi_a [rad] "angle of flange a", tau_a [N*m] "torque into flange a",
        phi_b [rad] "angle of flange b", tau_b [N*m] "torque into flange b",
        phi_support [rad] "angle of the support", tau_support [N*m] "torque into the support";
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    pole support = (phi_support, flow tau_support) at bottom;
    fn mu_pos(x) = (if nmu == 1 then mu_pos_mu[1] else interp(x, mu_pos_w, mu_pos_mu)
        + (mu_pos_mu[nmu] - mu_pos_mu[max(nmu - 1, 1)])/(mu_pos_w[nmu] - mu_pos_w[max(nmu - 1, 1)]
           + (if nmu == 1 then 1 else 0))*max(x - mu_pos_w[nmu], 0));
    mu0 = mu_pos(0);
    phi = phi_a - phi_support;
    phi_b = phi_a;
    w = der(phi);
    a = der(w);
    w_relfric = w;
    a_relfric = a;
    tau_a + tau_b - tau = 0;
    f_n = fn_max*f_normalized;
    tau0 = mu0*cgeo*f_n;
    tau0_max = peak*tau0;
    free = f_n <= 0;
    mu = (if startForward then mu_pos(w)
          else if startBackward then -mu_pos(-w)
          else if pre(mode) == Forward then mu_pos(w)
          else -mu_pos(-w));
    tau = (if lockedNow() then sa*unitTorque else if free then 0 else mu*cgeo*f_n);
    lossPower = tau*w_relfric;
    0 = if useSupport then tau_support + tau_a + tau_b else phi_support;
}

/// A clutch (the MSL's Clutch, a PartialFriction with relative states): Coulomb friction
/// between two flanges, pressed by `f_n = fn_max*f_normalized` and engaged while `f_n > 0`;
/// sliding, `tau = mu*cgeo*f_n` with `mu` from the table `mu_pos` at the relative speed `w_rel`
/// (its columns `mu_pos_w`, `mu_pos_mu`), stuck up to `peak` times the torque at rest, and no
/// torque when disengaged.
component Clutch extends PartialFriction {
    const nmu = 1 "rows of the table mu_pos";
    param mu_pos_w[nmu] = [0] [rad/s] "mu_pos[:, 1]: the relative angular velocities, >= 0 and increasing";
    param mu_pos_mu[nmu] = [0.5] [1] "mu_pos[:, 2]: the positive sliding friction coefficient at each";
    param peak = 1 [1] "peak for the maximum value of mu at w == 0 (mu0_max = peak*mu_pos[1, 2])";
    param cgeo = 1 [m] "geometry constant containing the friction distribution assumption (an effective radius)";
    param fn_max = 1 [N] "maximum normal force";
    var phi_rel [rad] "relative rotation angle (= flange_b.phi - flange_a.phi)",
        w_rel [rad/s] "relative angular velocity (= der(phi_rel))",
        a_rel [rad/s^2] "relative angular acceleration (= der(w_rel))",
        tau [N*m] "torque between the flanges (= flange_b.tau)",
        mu [1] "friction coefficient", mu0 [1] "friction coefficient for w_rel = 0 and forward sliding",
        f_n [N] "normal force (= fn_max*f_normalized)",
        f_normalized [1] "normalized force signal 0..1, the input (the clutch is engaged if > 0)",
        phi_a [rad] "angle of flange a", tau_a [N*m] "torque into flange a",
        phi_b [rad] "angle of flange b", tau_b [N*m] "torque into flange b";
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    state phi_rel, w_rel;
    fn mu_pos(x) = (if nmu == 1 then mu_pos_mu[1] else interp(x, mu_pos_w, mu_pos_mu)
        + (mu_pos_mu[nmu] - mu_pos_mu[max(nmu - 1, 1)])/(mu_pos_w[nmu] - mu_pos_w[max(nmu - 1, 1)]
           + (if nmu == 1 then 1 else 0))*max(x - mu_pos_w[nmu], 0));
    mu0 = mu_pos(0);
    phi_rel = phi_b - phi_a;
    w_rel = der(phi_rel);
    a_rel = der(w_rel);
    tau_b = tau;
    tau_a = -tau;
    w_relfric = w_rel;
    a_relfric = a_rel;
    f_n = fn_max*f_normalized;
    free = f_n <= 0;
    tau0 = mu0*cgeo*f_n;
    tau0_max = peak*tau0;
    mu = (if startForward then mu_pos(w_rel)
          else if startBackward then -mu_pos(w_rel)
          else if pre(mode) == Forward then mu_pos(w_rel)
          else -mu_pos(-w_rel));
    tau = (if lockedNow() then sa*unitTorque else if free then 0 else mu*cgeo*f_n);
    lossPower = tau*w_relfric;
}

/// A freewheel in parallel with a clutch (the MSL's OneWayClutch): while `w_rel > 0` the
/// freewheel runs free and the clutch, pressed by `f_n = fn_max*f_normalized`, slides with `tau =
/// mu*cgeo*f_n`; where `w_rel` would turn negative the freewheel locks (`stuck`, `locked`, `a_rel
/// = 0`, the torque `sa`) until the torque through it turns forward beyond the clutch's static
/// friction (`startForward`). `mode` (not in the MSL) says 1 freewheeling, 0 stuck.
component OneWayClutch {
    const nmu = 1 "rows of the table mu_pos";
    param mu_pos_w[nmu] = [0] [rad/s] "mu_pos[:, 1]: the relative angular velocities, >= 0 and increasing";
    param mu_pos_mu[nmu] = [0.5] [1] "mu_pos[:, 2]: the positive sliding friction coefficient at each";
    param peak = 1 [1] "peak for the maximum value of mu at w == 0 (mu0_max = peak*mu_pos[1, 2])";
    param cgeo = 1 [m] "geometry constant containing the friction distribution assumption (an effective radius)";
    param fn_max = 1 [N] "maximum normal force";
    param w_small = 1e10 [rad/s] "relative angular velocity near to zero if jumps due to a reinit of the velocity can occur";
    param peak2 = max(peak, 1 + eps0) [1] "peak of the static friction, at least 1 + eps0";
    const eps0 = 1.0e-4 "relative hysteresis epsilon";
    const Integer Unknown = 3 "value of mode before the start";
    const Boolean useHeatPort = false "= true, if the losses leave through heatPort, otherwise the port is unused (held at 293.15 K)";
    const unitAngularAcceleration = 1 [rad/s^2];
    const unitTorque = 1 [N*m];
    var phi_rel [rad] "relative rotation angle (= flange_b.phi - flange_a.phi)",
        w_rel [rad/s] "relative angular velocity (= der(phi_rel))",
        a_rel [rad/s^2] "relative angular acceleration (= der(w_rel))",
        tau [N*m] "torque between the flanges (= flange_b.tau)",
        u [1] "normalized force input signal (0..1)",
        mu [1] "friction coefficient", mu0 [1] "friction coefficient for w_rel = 0 and sliding",
        f_n [N] "normal force (= fn_max*u)",
        tau0 [N*m] "friction torque for w_rel = 0 and sliding",
        tau0_max [N*m] "maximum friction torque for w_rel = 0 and locked",
        tau0_max_low [N*m] "lowest value for tau0_max",
        sa [1] "path parameter of the friction characteristic tau = f(a_rel)",
        f_normalized [1] "normalized force signal 0..1, the input (the clutch is engaged if > 0)",
        lossPower [W] "power turned into heat", heatPort_T [K] "temperature of the heat port",
        heatPort_Q [W] "heat flow into the heat port",
        phi_a [rad] "angle of flange a", tau_a [N*m] "torque into flange a",
        phi_b [rad] "angle of flange b", tau_b [N*m] "torque into flange b";
    discrete Boolean free [1] "= true, if the clutch is not engaged";
    discrete Boolean startForward [1] "= true, if w_rel = 0 and start of forward sliding, or w_rel > w_small";
    discrete Boolean locked [1] "= true, if w_rel = 0 and not sliding";
    discrete Boolean stuck [1] "= true, if w_rel = 0 (locked or starting to slide forward)";
    discrete Integer mode = Unknown [1] "1: freewheeling (sliding forward), 0: stuck (3: unknown before the start)";
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    pole heatPort = (heatPort_T, flow heatPort_Q) at bottom;
    state phi_rel, w_rel;
    fn mu_pos(x) = (if nmu == 1 then mu_pos_mu[1] else interp(x, mu_pos_w, mu_pos_mu)
        + (mu_pos_mu[nmu] - mu_pos_mu[max(nmu - 1, 1)])/(mu_pos_w[nmu] - mu_pos_w[max(nmu - 1, 1)]
           + (if nmu == 1 then 1 else 0))*max(x - mu_pos_w[nmu], 0));
    phi_rel = phi_b - phi_a;
    w_rel = der(phi_rel);
    a_rel = der(w_rel);
    tau_b = tau;
    tau_a = -tau;
    mu0 = mu_pos(0);
    tau0_max_low = eps0*mu0*cgeo*fn_max;
    u = f_normalized;
    free = u <= 0;
    f_n = (if free then 0 else fn_max*u);
    tau0 = mu0*cgeo*f_n;
    tau0_max = (if free then tau0_max_low else peak2*tau0);
    // the MSL's `initial()` here is `pre(mode) == Unknown`, true in the first round of the
    // start only: no flag stays set from the start until the first event
    startForward = pre(stuck) and (sa > tau0_max/unitTorque or pre(startForward)
                   and sa > tau0/unitTorque or w_rel > w_small) or pre(mode) == Unknown and w_rel > 0;
    locked = pre(stuck) and not startForward;
    fn lockedNow() = pre(stuck) and not startForward;
    mu = mu_pos(w_rel);
    a_rel = unitAngularAcceleration*(if lockedNow() then 0 else sa - tau0/unitTorque);
    tau = (if lockedNow() then sa*unitTorque else if free then 0 else mu*cgeo*f_n);
    stuck = locked or w_rel <= 0;
    mode = (if stuck then 0 else 1);
    lossPower = (if stuck then 0 else tau*w_rel);
    0 = if useHeatPort then heatPort_Q + lossPower else heatPort_T - 293.15;
}

/// An ideal planetary gear (the MSL's IdealPlanetary): `(1 + ratio)*carrier.phi = sun.phi +
/// ratio*ring.phi`, `ring.tau = ratio*sun.tau`, `carrier.tau = -(1 + ratio)*sun.tau`, `ratio`
/// the number of the ring's teeth over the sun's.
component IdealPlanetary {
    param ratio = 100/50 [1] "number of ring teeth over sun teeth";
    var phi_sun [rad] "angle of the sun", tau_sun [N*m] "torque into the sun",
        phi_carrier [rad] "angle of the carrier", tau_carrier [N*m] "torque into the carrier",
        phi_ring [rad] "angle of the ring", tau_ring [N*m] "torque into the ring";
    pole sun = (phi_sun, flow tau_sun);
    pole carrier = (phi_carrier, flow tau_carrier);
    pole ring = (phi_ring, flow tau_ring);
    (1 + ratio)*phi_carrier = phi_sun + ratio*phi_ring;
    tau_ring = ratio*tau_sun;
    tau_carrier = -(1 + ratio)*tau_sun;
}

/// A rotational and a translational flange with their supports (the MSL's
/// PartialElementaryRotationalToTranslational): `flangeR` (angle, torque) and `flangeT`
/// (position in m, force in N, as translational's flanges), each support taking the reaction of
/// its flange where `useSupportR`/`useSupportT`, and otherwise grounded at 0.
component PartialElementaryRotationalToTranslational {
    const Boolean useSupportR = false "= true, if the rotational support flange is used, otherwise it is grounded at 0";
    const Boolean useSupportT = false "= true, if the translational support flange is used, otherwise it is grounded at 0";
    var phi_flangeR [rad] "angle of the rotational flange", tau_flangeR [N*m] "torque into it",
        s_flangeT [m] "position of the translational flange", f_flangeT [N] "force into it",
        phi_supportR [rad] "angle of the rotational support", tau_supportR [N*m] "torque into it",
        s_supportT [m] "position of the translational support", f_supportT [N] "force into it";
    pole flangeR = (phi_flangeR, flow tau_flangeR) at left;
    pole flangeT = (s_flangeT, flow f_flangeT) at right;
    pole supportR = (phi_supportR, flow tau_supportR) at bottom;
    pole supportT = (s_supportT, flow f_supportT) at bottom;
    0 = if useSupportR then tau_supportR + tau_flangeR else phi_supportR;
    0 = if useSupportT then f_supportT + f_flangeT else s_supportT;
}

/// A gearbox from rotation to translation, such as a rack and pinion (the MSL's IdealGearR2T):
/// `flangeR.phi - supportR.phi = ratio*(flangeT.s - supportT.s)`, `0 = ratio*flangeR.tau +
/// flangeT.f`, no power lost; its translational flange connects to translational's flanges.
component IdealGearR2T extends PartialElementaryRotationalToTranslational {
    param ratio = 1 [rad/m] "transmission ratio (flangeR.phi/flangeT.s)";
    phi_flangeR - phi_supportR = ratio*(s_flangeT - s_supportT);
    0 = ratio*tau_flangeR + f_flangeT;
}

/// An ideal rolling wheel without inertia (the MSL's IdealRollingWheel): `(flangeR.phi -
/// supportR.phi)*radius = flangeT.s - supportT.s`, `0 = radius*flangeT.f + flangeR.tau`.
component IdealRollingWheel extends PartialElementaryRotationalToTranslational {
    param radius = 0.3 [m] "wheel radius";
    (phi_flangeR - phi_supportR)*radius = s_flangeT - s_supportT;
    0 = radius*f_flangeT + tau_flangeR;
}

/// A rotating inertia between hard stops, with Stribeck friction: the rotational counterpart
/// of translational's MassWithStopAndFriction (the MSL's rotational library has no hard stop
/// of its own). PartialFriction's state machine (`mode` -1, 0, 1; `startForward`,
/// `startBackward`, `locked`) with the friction torque `tau_prop*w + tau_Coulomb +
/// tau_Stribeck*exp(-fexp*|w|)` against the rotation, stuck up to `1.001*(tau_Coulomb +
/// tau_Stribeck)`; `stopped` is -1 at the stop `phi_min`, 1 at `phi_max`, else 0, and on
/// reaching a stop the inertia is put on it at rest, where it stays until a torque pulls it away.
component InertiaWithStopAndFriction {
    param J = 1 [kg*m^2] "moment of inertia";
    param phi_max = 25 [rad] "upper stop of the angle";
    param phi_min = -25 [rad] "lower stop of the angle";
    param w_small = 1e-3 [rad/s] "angular velocity near to zero";
    param tau_prop = 1 [N*m*s/rad] "velocity dependent friction";
    param tau_Coulomb = 5 [N*m] "constant friction: Coulomb torque";
    param tau_Stribeck = 10 [N*m] "Stribeck effect";
    param fexp = 2 [s/rad] "exponential decay";
    const Boolean useHeatPort = false "= true, if the losses leave through heatPort, otherwise the port is unused (held at 293.15 K)";
    const Integer Unknown = 3 "value of mode is not known";
    const Integer Free = 2 "element is not active";
    const Integer Forward = 1 "w > 0 (forward sliding)";
    const Integer Stuck = 0 "w = 0 (forward sliding, locked or backward sliding)";
    const Integer Backward = -1 "w < 0 (backward sliding)";
    const unitAngularAcceleration = 1 [rad/s^2];
    const unitTorque = 1 [N*m];
    var phi [rad] "angle of the inertia and its flanges", w [rad/s] "angular velocity",
        a [rad/s^2] "angular acceleration",
        w_relfric [rad/s] "relative angular velocity between the frictional surfaces",
        a_relfric [rad/s^2] "relative angular acceleration between the frictional surfaces",
        tau [N*m] "friction torque (positive, if directed against w)",
        tau0 [N*m] "friction torque for w = 0 and forward sliding",
        tau0_max [N*m] "maximum friction torque for w = 0 and locked",
        sa [1] "path parameter of the friction characteristic tau = f(a_relfric)",
        lossPower [W] "power turned into heat", heatPort_T [K] "temperature of the heat port",
        heatPort_Q [W] "heat flow into the heat port",
        phi_a [rad] "angle of flange a", tau_a [N*m] "torque into flange a",
        phi_b [rad] "angle of flange b", tau_b [N*m] "torque into flange b";
    discrete Boolean free [1] "= true, if the frictional element is not active";
    discrete Boolean startForward [1] "= true, if w = 0 and start of forward sliding";
    discrete Boolean startBackward [1] "= true, if w = 0 and start of backward sliding";
    discrete Boolean locked [1] "= true, if w = 0 and not sliding";
    discrete Integer mode = Unknown [1] "mode of friction (-1: backward sliding, 0: stuck, 1: forward sliding, 2: inactive, 3: unknown)";
    discrete Integer stopped [1] "mode of the stop (-1: hard stop at phi_min, 0: no stop, 1: hard stop at phi_max)";
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    pole heatPort = (heatPort_T, flow heatPort_Q) at bottom;
    state phi, w;
    phi_a = phi;
    phi_b = phi;
    // the MSL's `initial()` here is `pre(mode) == Unknown`, true in the first round of the
    // start only: no flag stays set from the start until the first event
    startForward = pre(mode) == Stuck and (sa > tau0_max/unitTorque and phi < phi_max
                   or pre(startForward) and sa > tau0/unitTorque and phi < phi_max)
                   or pre(mode) == Backward and w_relfric > w_small
                   or pre(mode) == Unknown and w_relfric > 0;
    startBackward = pre(mode) == Stuck and (sa < -tau0_max/unitTorque and phi > phi_min
                    or pre(startBackward) and sa < -tau0/unitTorque and phi > phi_min)
                    or pre(mode) == Forward and w_relfric < -w_small
                    or pre(mode) == Unknown and w_relfric < 0;
    locked = not free and not (pre(mode) == Forward or startForward or pre(mode) == Backward
                               or startBackward);
    // `locked` as of the present mode, for the continuous equations: a round of the event
    // iteration then holds a stuck element (no start flag) at once, and never mixes the mode
    // it leaves with the branch of another
    fn lockedNow() = not free and not (pre(mode) == Forward or startForward
                                       or pre(mode) == Backward or startBackward);
    a_relfric/unitAngularAcceleration = (if lockedNow() then 0 else if free then sa
        else if startForward then sa - tau0_max/unitTorque
        else if startBackward then sa + tau0_max/unitTorque
        else if pre(mode) == Forward then sa - tau0_max/unitTorque
        else sa + tau0_max/unitTorque);
    mode = (if free then Free
            else if (pre(mode) == Forward or pre(mode) == Free or startForward) and w_relfric > 0
                    and phi < phi_max then Forward
            else if (pre(mode) == Backward or pre(mode) == Free or startBackward)
                    and w_relfric < 0 and phi > phi_min then Backward
            else Stuck);
    tau0 = tau_Coulomb + tau_Stribeck;
    tau0_max = tau0*1.001;
    free = tau0 <= 0 and tau_prop <= 0 and phi > phi_min and phi < phi_max;
    w = der(phi);
    a = der(w);
    w_relfric = w;
    a_relfric = a;
    0 = tau_a + tau_b - tau - J*a;
    tau = (if lockedNow() then sa*unitTorque else if free then 0
           else if startForward then tau_prop*w + tau_Coulomb + tau_Stribeck
           else if startBackward then tau_prop*w - tau_Coulomb - tau_Stribeck
           else if pre(mode) == Forward then tau_prop*w + tau_Coulomb + tau_Stribeck*exp(-fexp*abs(w))
           else tau_prop*w - tau_Coulomb - tau_Stribeck*exp(-fexp*abs(w)));
    lossPower = tau*w_relfric;
    0 = if useHeatPort then heatPort_Q + lossPower else heatPort_T - 293.15;
    stopped = (if phi <= phi_min then -1 else if phi >= phi_max then 1 else 0);
    when stopped != 0 {
        reinit(phi, if stopped < 0 then phi_min else phi_max);
        reinit(w, 0);
    }
}

// ---- sources ----------------------------------------------------------------------------------

/// A flange and a support for sources (the MSL's PartialElementaryOneFlangeAndSupport2): the
/// support takes the reaction, `support.tau = -flange.tau`, where `useSupport`, and is
/// otherwise grounded at 0.
component PartialElementaryOneFlangeAndSupport2 {
    const Boolean useSupport = false "= true, if the support flange is used, otherwise it is grounded at 0";
    var phi_flange [rad] "angle of the flange", tau_flange [N*m] "torque into the flange",
        phi_support [rad] "angle of the support", tau_support [N*m] "torque into the support";
    pole flange = (phi_flange, flow tau_flange) at right;
    pole support = (phi_support, flow tau_support) at bottom;
    0 = if useSupport then tau_support + tau_flange else phi_support;
}

/// A torque at the flange (the MSL's PartialTorque): `phi = flange.phi - support.phi`. The
/// torque sources extend it.
component PartialTorque extends PartialElementaryOneFlangeAndSupport2 {
    var phi [rad] "angle of the flange relative to the support (= flange.phi - support.phi)";
    phi = phi_flange - phi_support;
}

/// A flange turned to the angle `phi_ref`, the input (the MSL's Sources.Position): with
/// `exact`, `phi = phi_ref`; otherwise through a critically damped second-order filter of
/// frequency `f_crit`, `a = ((phi_ref - phi)*w_crit - af*w)*(w_crit/bf)`, starting at `phi_ref`.
component Position extends PartialTorque {
    const Boolean exact = false "= true, if the flange follows phi_ref exactly, otherwise filtered";
    const af = 1.3617 "s coefficient of the Bessel filter";
    const bf = 0.6180 "s*s coefficient of the Bessel filter";
    param f_crit = 50 [Hz] "if not exact, critical frequency of the filter";
    param w_crit = 2*pi*f_crit [rad/s] "critical angular frequency";
    var w [rad/s] "if not exact, angular velocity of the flange, else 0",
        a [rad/s^2] "if not exact, angular acceleration of the flange, else 0",
        phi_ref [rad] "reference angle of the flange, the input";
    init phi = phi_ref;
    0 = if exact then phi - phi_ref else w - der(phi);
    0 = if exact then w else a - der(w);
    0 = if exact then a else a - ((phi_ref - phi)*w_crit - af*w)*(w_crit/bf);
}

/// A flange turned at the speed `w_ref`, the input (the MSL's Sources.Speed): with `exact`,
/// `w = w_ref`; otherwise through a first-order filter of frequency `f_crit`, `a = (w_ref -
/// w)*w_crit`, starting at `w_ref`; the angle starts at 0.
component Speed extends PartialTorque {
    const Boolean exact = false "= true, if the flange follows w_ref exactly, otherwise filtered";
    param f_crit = 50 [Hz] "if not exact, critical frequency of the filter";
    param w_crit = 2*pi*f_crit [rad/s] "critical angular frequency";
    var w [rad/s] "angular velocity of the flange",
        a [rad/s^2] "if not exact, angular acceleration of the flange, else 0",
        w_ref [rad/s] "reference angular velocity of the flange, the input";
    init phi = 0;
    init w = w_ref;
    w = der(phi);
    0 = if exact then w - w_ref else a - der(w);
    0 = if exact then a else a - (w_ref - w)*w_crit;
}

/// A flange turned with the angular acceleration `a_ref`, the input (the MSL's
/// Sources.Accelerate): `a = a_ref`, starting at rest at 0.
component Accelerate extends PartialTorque {
    var w [rad/s] "angular velocity of the flange", a [rad/s^2] "angular acceleration of the flange",
        a_ref [rad/s^2] "angular acceleration of the flange, the input";
    init phi = 0;
    init w = 0;
    w = der(phi);
    a = der(w);
    a = a_ref;
}

/// A torque between two flanges (the MSL's Sources.Torque2): the input `tau` with
/// `flange_a.tau = tau` and `flange_b.tau = -tau`.
component Torque2 {
    var tau [N*m] "torque driving the two flanges, the input", phi_a [rad] "angle of flange a",
        tau_a [N*m] "torque into flange a", phi_b [rad] "angle of flange b",
        tau_b [N*m] "torque into flange b";
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    tau_a = tau;
    tau_b = -tau;
}

/// A constant torque, whatever the speed (the MSL's ConstantTorque): `tau = -flange.tau =
/// tau_constant`.
component ConstantTorque extends PartialTorque {
    param tau_constant [N*m] "constant torque (if negative, a load in the positive direction of rotation)";
    var w [rad/s] "angular velocity of the flange relative to the support (= der(phi))",
        tau [N*m] "accelerating torque at the flange (= -flange.tau)";
    w = der(phi);
    tau = -tau_flange;
    tau = tau_constant;
}

/// A constant speed, whatever the torque (the MSL's ConstantSpeed): `w = der(phi) = w_fixed`.
component ConstantSpeed extends PartialTorque {
    param w_fixed [rad/s] "fixed speed";
    var w [rad/s] "angular velocity of the flange relative to the support (= der(phi))";
    w = der(phi);
    w = w_fixed;
}

/// A torque of constant size, changing sign with the speed (the MSL's SignTorque): `tau =
/// tau_nominal*sgn(w)` with the sign regularized below `w0` by `reg`: 1 Exp (`2/(1 +
/// exp(-w/(0.01*w0))) - 1`, written as the equal `tanh(w/(0.02*w0))`), 2 Sine, 3 Linear, 4
/// CoSine (Modelica.Blocks.Types.Regularization).
component SignTorque extends PartialTorque {
    const Integer reg = 1 "regularization: 1 Exp, 2 Sine, 3 Linear, 4 CoSine";
    param tau_nominal [N*m] "nominal torque (if negative, a load)";
    param w0 = 0.1 [rad/s] "regularization below w0";
    var w [rad/s] "angular velocity of the flange relative to the support (= der(phi))",
        tau [N*m] "accelerating torque at the flange (= -flange.tau)";
    w = der(phi);
    tau = -tau_flange;
    tau = tau_nominal*(if reg == 1 then tanh(w/(0.02*w0))
                       else if reg == 2 then (if abs(w) >= w0 then sign(w) else sin(pi/2*w/w0))
                       else if reg == 3 then (if abs(w) >= w0 then sign(w) else w/w0)
                       else (if abs(w) >= w0 then sign(w) else sign(w)*(1 - cos(pi/2*w/w0))));
}

/// A torque proportional to the speed (the MSL's LinearSpeedDependentTorque): `tau =
/// tau_nominal*|w/w_nominal|`, or with `TorqueDirection = false` `tau_nominal*w/w_nominal`.
component LinearSpeedDependentTorque extends PartialTorque {
    param tau_nominal [N*m] "nominal torque (if negative, a load in the positive direction of rotation)";
    param Boolean TorqueDirection = true "same direction of the torque in both directions of rotation";
    param w_nominal [rad/s] "nominal speed";
    var w [rad/s] "angular velocity of the flange relative to the support (= der(phi))",
        tau [N*m] "accelerating torque at the flange (= -flange.tau)";
    w = der(phi);
    tau = -tau_flange;
    tau = (if TorqueDirection then tau_nominal*abs(w/w_nominal) else tau_nominal*(w/w_nominal));
}

/// A torque growing with the square of the speed (the MSL's QuadraticSpeedDependentTorque):
/// `tau = tau_nominal*(w/w_nominal)^2`, or with `TorqueDirection = false` the signed
/// `tau_nominal*w*|w|/w_nominal^2`.
component QuadraticSpeedDependentTorque extends PartialTorque {
    param tau_nominal [N*m] "nominal torque (if negative, a load in the positive direction of rotation)";
    param Boolean TorqueDirection = true "same direction of the torque in both directions of rotation";
    param w_nominal [rad/s] "nominal speed";
    var w [rad/s] "angular velocity of the flange relative to the support (= der(phi))",
        tau [N*m] "accelerating torque at the flange (= -flange.tau)";
    w = der(phi);
    tau = -tau_flange;
    tau = (if TorqueDirection then tau_nominal*(w/w_nominal)^2
           else tau_nominal*w*abs(w)/w_nominal^2);
}

/// An eddy current brake (the MSL's EddyCurrentTorque): `tau = flange.tau =
/// 2*tau_nominal*excitation^2*w_normalized/(1 + w_normalized^2)`, braking, with `w_normalized =
/// w/(w_nominal*(1 + alpha20*(TheatPort - TRef)))`, the most torque at the nominal speed; the
/// losses `tau*w` leave through `heatPort` where `useHeatPort` (at whose temperature the
/// nominal speed is taken), otherwise the temperature is `T`. The excitation is the input
/// `excitation` where `useExcitationInput`, else the parameter `constantExcitation`.
component EddyCurrentTorque extends PartialTorque {
    param tau_nominal [N*m] "maximum torque (always braking)";
    param w_nominal [rad/s] "nominal speed (gives the maximum torque) at the reference temperature";
    param TRef = 293.15 [K] "reference temperature";
    param alpha20 = 0 [1/K] "temperature coefficient of the material";
    const Boolean useExcitationInput = false "= true, if the excitation is an input";
    param constantExcitation = 1 [1] "excitation (1 gives the maximum torque), without the input";
    param T = 293.15 [K] "fixed device temperature if useHeatPort = false";
    const Boolean useHeatPort = false "= true, if the losses leave through heatPort";
    var tau [N*m] "torque into the flange (= flange.tau)",
        w [rad/s] "angular velocity of the flange relative to the support (= der(phi))",
        w_normalized [1] "relative speed w/w_nominal", TheatPort [K] "temperature of the device",
        excitation [1] "excitation (the input where useExcitationInput)",
        lossPower [W] "power turned into heat", heatPort_T [K] "temperature of the heat port",
        heatPort_Q [W] "heat flow into the heat port";
    pole heatPort = (heatPort_T, flow heatPort_Q) at bottom;
    tau = tau_flange;
    w = der(phi);
    w_normalized = w/(w_nominal*(1 + alpha20*(TheatPort - TRef)));
    0 = if useExcitationInput then 0 else excitation - constantExcitation;
    tau = 2*tau_nominal*excitation^2*w_normalized/(1 + w_normalized*w_normalized);
    lossPower = tau*w;
    TheatPort = heatPort_T;
    0 = if useHeatPort then heatPort_Q + lossPower else heatPort_T - T;
}

// ---- sensors ----------------------------------------------------------------------------------

/// An angle sensor (the MSL's AngleSensor): `phi = flange.phi`, no torque.
component AngleSensor {
    var phi [rad] "absolute angle of the flange, the output", tau [N*m] "torque into the flange";
    pole flange = (phi, flow tau) at left;
    tau = 0;
}

/// An angular acceleration sensor (the MSL's AccSensor): `w = der(flange.phi)`, `a = der(w)`,
/// no torque.
component AccSensor {
    var phi [rad] "angle of the flange", w [rad/s] "absolute angular velocity",
        a [rad/s^2] "absolute angular acceleration, the output", tau [N*m] "torque into the flange";
    pole flange = (phi, flow tau) at left;
    w = der(phi);
    a = der(w);
    tau = 0;
}

/// A torque sensor between two flanges at one angle (the MSL's TorqueSensor): `tau =
/// flange_a.tau = -flange_b.tau`.
component TorqueSensor {
    var tau [N*m] "torque through the sensor (= flange_a.tau), the output", phi_a [rad],
        tau_a [N*m], phi_b [rad], tau_b [N*m];
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    phi_a = phi_b;
    tau_a = tau;
    0 = tau_a + tau_b;
}

/// A power sensor between two flanges at one angle (the MSL's PowerSensor): `power =
/// flange_a.tau*der(flange_a.phi)`, the power that flows in at flange a.
component PowerSensor {
    var power [W] "power flowing in at flange a, the output", phi_a [rad], tau_a [N*m],
        phi_b [rad], tau_b [N*m];
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    phi_a = phi_b;
    0 = tau_a + tau_b;
    power = tau_a*der(phi_a);
}

/// The speed, torque and power between two flanges at one angle (the MSL's MultiSensor):
/// `tau = flange_a.tau`, `w = der(flange_a.phi)`, `power = tau*w`.
component MultiSensor {
    var power [W] "power flowing in at flange a", w [rad/s] "absolute angular velocity of flange a",
        tau [N*m] "torque through the sensor (= flange_a.tau)", phi_a [rad], tau_a [N*m],
        phi_b [rad], tau_b [N*m];
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    phi_a = phi_b;
    0 = tau_a + tau_b;
    w = der(phi_a);
    tau = tau_a;
    power = tau*w;
}

/// The relative angle of two flanges (the MSL's RelAngleSensor): `phi_rel = flange_b.phi -
/// flange_a.phi`, no torque.
component RelAngleSensor {
    var phi_rel [rad] "relative angle (= flange_b.phi - flange_a.phi), the output", phi_a [rad],
        tau_a [N*m], phi_b [rad], tau_b [N*m];
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    phi_rel = phi_b - phi_a;
    0 = tau_a + tau_b;
    0 = tau_a;
}

/// The relative angular velocity of two flanges (the MSL's RelSpeedSensor): `w_rel =
/// der(flange_b.phi - flange_a.phi)`, no torque.
component RelSpeedSensor {
    var phi_rel [rad] "relative angle (= flange_b.phi - flange_a.phi)",
        w_rel [rad/s] "relative angular velocity (= der(phi_rel)), the output", phi_a [rad],
        tau_a [N*m], phi_b [rad], tau_b [N*m];
    pole flange_a = (phi_a, flow tau_a) at left;
    pole flange_b = (phi_b, flow tau_b) at right;
    phi_rel = phi_b - phi_a;
    w_rel = der(phi_rel);
    0 = tau_a + tau_b;
    0 = tau_a;
}
