// One-dimensional translational mechanics: flanges carry the position and, as a flow, the force
// that enters the component there.

package translational;

/// A sliding mass of length `L`: `m*der(v) = flange_a.f + flange_b.f`, its flanges at
/// `s - L/2` and `s + L/2`.
component Mass {
    param m = 1 [kg] "mass";
    param L = 0 [m] "length";
    var s [m] "position of the centre", v [m/s] "velocity", a [m/s^2] "acceleration",
        s_a [m] "position of flange a", f_a [N] "force into flange a",
        s_b [m] "position of flange b", f_b [N] "force into flange b";
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    s_a = s - L/2;
    s_b = s + L/2;
    v = der(s);
    a = der(v);
    m*a = f_a + f_b;
}

/// Two flanges joined by a compliant element (Modelica's PartialCompliant): the relative
/// position and one force, `f` into flange b and out of flange a. The elements below extend it.
component PartialCompliant {
    var s_rel [m] "relative position, flange_b - flange_a", f [N] "force in the element",
        s_a [m], f_a [N], s_b [m], f_b [N];
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    s_rel = s_b - s_a;
    f_b = f;
    f_a = -f;
}

/// The old name of `PartialCompliant`, kept for one release.
component Compliant extends PartialCompliant { }

/// A linear spring: `f = c*(s_rel - s_rel0)`.
component Spring extends PartialCompliant {
    param c = 1 [N/m] "spring constant";
    param s_rel0 = 0 [m] "unstretched length";
    f = c*(s_rel - s_rel0);
}

/// A linear damper: `f = d*v_rel`; its relative position is preferred as a state.
component Damper extends PartialCompliant {
    param d = 0 [N*s/m] "damping constant";
    var v_rel [m/s] "relative velocity";
    state s_rel;
    v_rel = der(s_rel);
    f = d*v_rel;
}

/// A spring and a damper in parallel: `f = c*(s_rel - s_rel0) + d*v_rel`.
component SpringDamper extends PartialCompliant {
    param c = 1 [N/m] "spring constant";
    param d = 0 [N*s/m] "damping constant";
    param s_rel0 = 0 [m] "unstretched length";
    var v_rel [m/s] "relative velocity";
    state s_rel;
    v_rel = der(s_rel);
    f = c*(s_rel - s_rel0) + d*v_rel;
}

/// A spring-damper with play: no force while `|s_rel - s_rel0| < b/2`, a spring and a damper
/// on contact; the damping force never pulls the flanges together (like two of the MSL's
/// ElastoGap facing each other; the MSL's rotational ElastoBacklash). The contacts are events.
component ElastoBacklash extends PartialCompliant {
    param c = 1e5 [N/m] "contact stiffness";
    param d = 0 [N*s/m] "contact damping";
    param b = 0 [m] "total play";
    param s_rel0 = 0 [m] "relative position at the middle of the play";
    var v_rel [m/s] "relative velocity", gap [m] "penetration beyond the play",
        fc [N] "spring and damping force on contact";
    state s_rel;
    v_rel = der(s_rel);
    gap = (if s_rel - s_rel0 > b/2 then s_rel - s_rel0 - b/2
           else if s_rel - s_rel0 < -b/2 then s_rel - s_rel0 + b/2 else 0);
    fc = c*gap + d*v_rel;
    f = (if gap > 0 then max(fc, 0) else if gap < 0 then min(fc, 0) else 0);
}

/// A flange fixed in the housing at `s0`.
component Fixed {
    param s0 = 0 [m] "position of the flange";
    var s [m], f [N] "force into the housing";
    pole flange = (s, flow f);
    s = s0;
}

/// A force source (the MSL's Sources.Force): the input `f` drives the flange, `flange.f = -f`,
/// and the support takes the reaction; with `useSupport = false` the support is grounded at 0
/// (the MSL's default is false; here it is true, as the models written before it was an option
/// expect).
component Force {
    const Boolean useSupport = true "= true, if the support flange is used, otherwise it is grounded at 0";
    var f [N] "driving force, the input", s [m] "position of the flange", f_flange [N],
        s_s [m] "position of the support", f_s [N] "force into the support";
    pole flange = (s, flow f_flange) at right;
    pole support = (s_s, flow f_s) at bottom;
    f_flange = -f;
    0 = if useSupport then f_s - f else s_s;
}

/// A force source without support (the housing takes the reaction): `f` drives the flange. The
/// MSL's `Force(useSupport = false)` under its old name, kept for one release.
component ForceFixed {
    var f [N] "driving force, the input", s [m], f_flange [N];
    pole flange = (s, flow f_flange) at right;
    f_flange = -f;
}

/// A position sensor: `s` of the flange, no force.
component PositionSensor {
    var s [m] "position, the output", f [N];
    pole flange = (s, flow f) at left;
    f = 0;
}

/// A mass between two hard end stops at `smin` and `smax` (Modelica's MassWithStopAndFriction
/// without its friction): between them it slides freely, at a stop it bounces with the
/// coefficient of restitution `restitution` (0: it stays on the stop until the force pulls it away).
component MassWithStops {
    param m = 1 [kg] "mass";
    param smin = -1 [m] "position of the lower stop";
    param smax = 1 [m] "position of the upper stop";
    param restitution = 0 "coefficient of restitution";
    param v_small = 1e-6 [m/s] "rebound speed below which the mass stays on the stop";
    var s [m] "position", v [m/s] "velocity", a [m/s^2] "acceleration",
        f [N] "force into the flange", s_f [m];
    discrete stuck = 0 [1] "-1: held by the lower stop, 1: by the upper one, 0: free";
    pole flange = (s_f, flow f);
    s_f = s;
    v = der(s);
    a = der(v);
    m*a = (if stuck == 0 then f else 0);
    when s > smax and v > 0 {
        reinit(v, -restitution*v);
        stuck := (if restitution*v < v_small then 1 else 0);
    }
    when s < smin and v < 0 {
        reinit(v, -restitution*v);
        stuck := (if -restitution*v < v_small then -1 else 0);
    }
    when stuck == 1 and f < 0 { stuck := 0; }
    when stuck == -1 and f > 0 { stuck := 0; }
}

/// Coulomb friction with stiction between a flange and the housing: sliding, the force
/// `F_coulomb` opposes the velocity; stuck, the flange is held by a stiff contact at the place
/// where it stuck, until the force the contact takes exceeds the break-away force `F_stiction`.
/// Sticking (the velocity reversing) and breaking away are events.
component Friction {
    param F_coulomb = 1 [N] "sliding friction force";
    param F_stiction = 1.2 [N] "break-away force";
    param c_stick = 1e6 [N/m] "stiffness of the stuck contact";
    param d_stick = 1e4 [N*s/m] "damping of the stuck contact (at least 2*sqrt(c_stick*m) for the mass m it holds: an overshoot of the contact force breaks it away)";
    param v_small = 1e-6 [m/s] "speed the flange must exceed once before it can stick again";
    param s0 = 0 [m] "position of the flange at the start, stuck";
    var s [m] "position of the flange", v [m/s] "velocity of the flange",
        f [N] "force the friction takes, against the motion", f_flange [N];
    discrete mode = 0 [1] "0: stuck, 1: sliding forward, -1: sliding backward";
    discrete armed = 0 [1] "1 once the sliding speed has exceeded v_small";
    discrete s_stuck = s0 [m] "where it stuck";
    pole flange = (s, flow f_flange);
    f_flange = f;
    v = der(s);
    f = (if mode == 0 then c_stick*(s - s_stuck) + d_stick*v else mode*F_coulomb);
    when mode == 0 and f > F_stiction { mode := 1; armed := 0; }
    when mode == 0 and f < -F_stiction { mode := -1; armed := 0; }
    when mode != 0 and mode*v > v_small { armed := 1; }
    when armed == 1 and mode*v < 0 {
        mode := 0;
        armed := 0;
        s_stuck := s;
    }
}

/// Two flanges at a fixed distance (the MSL's PartialRigid): the centre `s`, flange a at
/// `s - L/2` and flange b at `s + L/2`. Rod and MassWithStopAndFriction extend it.
component PartialRigid {
    param L = 0 [m] "length of the component, from flange a to flange b";
    var s [m] "position of the centre", s_a [m] "position of flange a",
        f_a [N] "force into flange a", s_b [m] "position of flange b",
        f_b [N] "force into flange b";
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    s_a = s - L/2;
    s_b = s + L/2;
}

/// A rod without inertia (the MSL's Rod): its flanges `L` apart, `0 = flange_a.f + flange_b.f`.
component Rod extends PartialRigid {
    0 = f_a + f_b;
}

/// Two flanges joined by a compliant element whose relative position and velocity are the
/// preferred states (the MSL's PartialCompliantWithRelativeStates): `s_rel`, `v_rel =
/// der(s_rel)` and one force, `f` into flange b and out of flange a. ElastoGap extends it.
component PartialCompliantWithRelativeStates {
    var s_rel [m] "relative position (= flange_b.s - flange_a.s)",
        v_rel [m/s] "relative velocity (= der(s_rel))",
        f [N] "force between the flanges (= flange_b.f)",
        s_a [m] "position of flange a", f_a [N] "force into flange a",
        s_b [m] "position of flange b", f_b [N] "force into flange b";
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    state s_rel;
    s_rel = s_b - s_a;
    v_rel = der(s_rel);
    f_b = f;
    f_a = -f;
}

/// A spring and damper that only push, with a gap (the MSL's ElastoGap): in contact while
/// `s_rel < s_rel0`, the spring force `f_c = -f_ref*|(s_rel - s_rel0)/s_ref|^n` and the damping
/// force `d*v_rel` limited to `|f_d| <= |f_c|`, so that the contact never pulls; out of contact
/// no force. Touching and leaving are events; the damping losses `lossPower` leave through
/// `heatPort` where `useHeatPort`.
component ElastoGap extends PartialCompliantWithRelativeStates {
    param c = 1 [N/m] "spring constant";
    param d = 1 [N*s/m] "damping constant";
    param s_rel0 = 0 [m] "unstretched spring length";
    param s_ref = 1 [m] "reference relative compression at which f_c = f_ref";
    param f_ref = c*s_ref [N] "reference spring force at s_ref";
    param n = 1 [1] "exponent of the spring force (f_c = -f_ref*|(s_rel - s_rel0)/s_ref|^n)";
    const Boolean useHeatPort = false "= true, if the losses leave through heatPort, otherwise the port is unused (held at 293.15 K)";
    discrete Boolean contact [1] "= true, if in contact";
    var f_c [N] "spring force", f_d2 [N] "linear damping force",
        f_d [N] "damping force, limited by the spring force (|f_d| <= |f_c|)",
        ratio [1] "relative compression scaled to s_ref",
        lossPower [W] "power turned into heat", heatPort_T [K] "temperature of the heat port",
        heatPort_Q [W] "heat flow into the heat port";
    pole heatPort = (heatPort_T, flow heatPort_Q) at bottom;
    contact = s_rel < s_rel0;
    ratio = (s_rel - s_rel0)/s_ref;
    f_c = (if contact then -f_ref*abs(ratio)^n else 0);
    f_d2 = (if contact then d*v_rel else 0);
    f_d = (if contact then min(max(f_d2, f_c), -f_c) else 0);
    f = f_c + f_d;
    lossPower = f_d*v_rel;
    0 = if useHeatPort then heatPort_Q + lossPower else heatPort_T - 293.15;
}

/// The state machine of Coulomb friction with stiction (the MSL's PartialFriction), the base of
/// SupportFriction and Brake: `mode` is -1 sliding backward, 0 stuck, 1 sliding forward (2 not
/// active, 3 unknown before the start), from discrete equations on `pre(mode)`; `startForward`
/// and `startBackward` hold while a stuck element starts to slide, `locked` while it holds.
/// Locked, `a_relfric = 0` and the friction force is the path parameter `sa` (in N); sliding,
/// `a_relfric = sa -+ f0_max` and the force follows the characteristic of the element. The
/// losses `lossPower` leave through `heatPort` where `useHeatPort`.
component PartialFriction {
    param v_small = 1e-3 [m/s] "relative velocity near to zero";
    const Boolean useHeatPort = false "= true, if the losses leave through heatPort, otherwise the port is unused (held at 293.15 K)";
    const Integer Unknown = 3 "value of mode is not known";
    const Integer Free = 2 "element is not active";
    const Integer Forward = 1 "v_relfric > 0 (forward sliding)";
    const Integer Stuck = 0 "v_relfric = 0 (forward sliding, locked or backward sliding)";
    const Integer Backward = -1 "v_relfric < 0 (backward sliding)";
    const unitAcceleration = 1 [m/s^2];
    const unitForce = 1 [N];
    var v_relfric [m/s] "relative velocity between the frictional surfaces",
        a_relfric [m/s^2] "relative acceleration between the frictional surfaces",
        f0 [N] "friction force for v_relfric = 0 and forward sliding",
        f0_max [N] "maximum friction force for v_relfric = 0 and locked",
        sa [1] "path parameter of the friction characteristic f = f(a_relfric)",
        lossPower [W] "power turned into heat", heatPort_T [K] "temperature of the heat port",
        heatPort_Q [W] "heat flow into the heat port";
    discrete Boolean free [1] "= true, if the frictional element is not active";
    discrete Boolean startForward [1] "= true, if v_relfric = 0 and start of forward sliding";
    discrete Boolean startBackward [1] "= true, if v_relfric = 0 and start of backward sliding";
    discrete Boolean locked [1] "= true, if v_relfric = 0 and not sliding";
    discrete Integer mode = Unknown [1] "mode of friction (-1: backward sliding, 0: stuck, 1: forward sliding, 2: inactive, 3: unknown)";
    pole heatPort = (heatPort_T, flow heatPort_Q) at bottom;
    // the MSL's `initial()` here is `pre(mode) == Unknown`, true in the first round of the
    // start only: no flag stays set from the start until the first event
    startForward = pre(mode) == Stuck and (sa > f0_max/unitForce or pre(startForward)
                   and sa > f0/unitForce) or pre(mode) == Backward and v_relfric > v_small
                   or pre(mode) == Unknown and v_relfric > 0;
    startBackward = pre(mode) == Stuck and (sa < -f0_max/unitForce or pre(startBackward)
                    and sa < -f0/unitForce) or pre(mode) == Forward and v_relfric < -v_small
                    or pre(mode) == Unknown and v_relfric < 0;
    locked = not free and not (pre(mode) == Forward or startForward or pre(mode) == Backward
                               or startBackward);
    // `locked` as of the present mode, for the continuous equations: a round of the event
    // iteration then holds a stuck element (no start flag) at once, and never mixes the mode
    // it leaves with the branch of another
    fn lockedNow() = not free and not (pre(mode) == Forward or startForward
                                       or pre(mode) == Backward or startBackward);
    a_relfric/unitAcceleration = (if lockedNow() then 0 else if free then sa
        else if startForward then sa - f0_max/unitForce
        else if startBackward then sa + f0_max/unitForce
        else if pre(mode) == Forward then sa - f0_max/unitForce
        else if pre(mode) == Backward then sa + f0_max/unitForce
        else sa - sign(v_relfric)*f0_max/unitForce);
    mode = (if free then Free
            else if (pre(mode) == Forward or pre(mode) == Free or startForward) and v_relfric > 0
                 then Forward
            else if (pre(mode) == Backward or pre(mode) == Free or startBackward)
                    and v_relfric < 0 then Backward
            else Stuck);
    0 = if useHeatPort then heatPort_Q + lossPower else heatPort_T - 293.15;
}

/// Coulomb friction between two rigidly joined flanges and the support (the MSL's
/// SupportFriction, a PartialFriction): sliding, the force `f` of the table `f_pos` at the
/// speed (its columns `f_pos_v` >= 0 and `f_pos_f`, linear between the rows and extrapolated
/// from the last two), against the motion; stuck, whatever holds the flanges, up to
/// `f0_max = peak*f_pos[1, 2]`.
component SupportFriction extends PartialFriction {
    const nf = 1 "rows of the table f_pos";
    param f_pos_v[nf] = [0] [m/s] "f_pos[:, 1]: the velocities, >= 0 and increasing";
    param f_pos_f[nf] = [1] [N] "f_pos[:, 2]: the positive sliding friction force at each";
    param peak = 1 [1] "peak for the maximum friction force at v == 0 (f0_max = peak*f_pos[1, 2])";
    const Boolean useSupport = false "= true, if the support flange is used, otherwise it is grounded at 0";
    var s [m] "position of the flanges relative to the support (= flange_a.s - support.s)",
        f [N] "friction force", v [m/s] "absolute velocity of flange_a and flange_b",
        a [m/s^2] "absolute acceleration of flange_a and flange_b",
        s_a [m] "position of flange a", f_a [N] "force into flange a",
        s_b [m] "position of flange b", f_b [N] "force into flange b",
        s_support [m] "position of the support", f_support [N] "force into the support";
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    pole support = (s_support, flow f_support) at bottom;
    fn f_pos(x) = (if nf == 1 then f_pos_f[1] else interp(x, f_pos_v, f_pos_f)
        + (f_pos_f[nf] - f_pos_f[max(nf - 1, 1)])/(f_pos_v[nf] - f_pos_v[max(nf - 1, 1)]
           + (if nf == 1 then 1 else 0))*max(x - f_pos_v[nf], 0));
    f0 = f_pos(0);
    f0_max = peak*f0;
    free = false;
    s = s_a - s_support;
    s_a = s_b;
    v = der(s);
    a = der(v);
    v_relfric = v;
    a_relfric = a;
    f_a + f_b - f = 0;
    f = (if lockedNow() then sa*unitForce
         else if startForward then f_pos(v)
         else if startBackward then -f_pos(-v)
         else if pre(mode) == Forward then f_pos(v)
         else -f_pos(-v));
    lossPower = f*v_relfric;
    0 = if useSupport then f_support + f_a + f_b else s_support;
}

/// A brake (the MSL's translational Brake, a PartialFriction): Coulomb friction between the
/// rigidly joined flanges and the support, pressed by the normal force `f_n = fn_max*f_normalized`
/// (the MSL's `fn`; `fn` is a keyword here) and active while `f_n > 0`; sliding, `f =
/// mu*cgeo*f_n` with `mu` from the table `mu_pos` at the speed (its columns `mu_pos_v`,
/// `mu_pos_mu`), stuck up to `peak` times the force at rest.
component Brake extends PartialFriction {
    const nmu = 1 "rows of the table mu_pos";
    param mu_pos_v[nmu] = [0] [m/s] "mu_pos[:, 1]: the velocities, >= 0 and increasing";
    param mu_pos_mu[nmu] = [0.5] [1] "mu_pos[:, 2]: the positive sliding friction coefficient at each";
    param peak = 1 [1] "peak for the maximum value of mu at v == 0 (mu0_max = peak*mu_pos[1, 2])";
    param cgeo = 1 [1] "geometry constant containing the friction distribution assumption";
    param fn_max = 1 [N] "maximum normal force";
    const Boolean useSupport = false "= true, if the support flange is used, otherwise it is grounded at 0";
    var s [m] "position of the flanges relative to the support",
        f [N] "brake friction force", v [m/s] "absolute velocity of flange_a and flange_b",
        a [m/s^2] "absolute acceleration of flange_a and flange_b",
        mu [1] "friction coefficient", mu0 [1] "friction coefficient for v = 0 and forward sliding",
        f_n [N] "normal force (= fn_max*f_normalized)",
        f_normalized [1] "normalized force signal 0..1, the input (the brake is active if > 0)",
        s_a [m] "position of flange a", f_a [N] "force into flange a",
        s_b [m] "position of flange b", f_b [N] "force into flange b",
        s_support [m] "position of the support", f_support [N] "force into the support";
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    pole support = (s_support, flow f_support) at bottom;
    fn mu_pos(x) = (if nmu == 1 then mu_pos_mu[1] else interp(x, mu_pos_v, mu_pos_mu)
        + (mu_pos_mu[nmu] - mu_pos_mu[max(nmu - 1, 1)])/(mu_pos_v[nmu] - mu_pos_v[max(nmu - 1, 1)]
           + (if nmu == 1 then 1 else 0))*max(x - mu_pos_v[nmu], 0));
    mu0 = mu_pos(0);
    s = s_a - s_support;
    s_a = s_b;
    v = der(s);
    a = der(v);
    v_relfric = v;
    a_relfric = a;
    f_a + f_b - f = 0;
    f_n = fn_max*f_normalized;
    f0 = mu0*cgeo*f_n;
    f0_max = peak*f0;
    free = f_n <= 0;
    mu = (if startForward then mu_pos(v)
          else if startBackward then -mu_pos(-v)
          else if pre(mode) == Forward then mu_pos(v)
          else -mu_pos(-v));
    f = (if lockedNow() then sa*unitForce else if free then 0 else mu*cgeo*f_n);
    lossPower = f*v_relfric;
    0 = if useSupport then f_support + f_a + f_b else s_support;
}

/// A sliding mass with hard stops and Stribeck friction (the MSL's MassWithStopAndFriction):
/// PartialFriction's state machine (`mode` -1, 0, 1; `startForward`, `startBackward`,
/// `locked`) with the friction force `F_prop*v + F_Coulomb + F_Stribeck*exp(-fexp*|v|)` against
/// the motion, stuck up to `1.001*(F_Coulomb + F_Stribeck)`; `stopped` is -1 at the stop `smin`,
/// 1 at `smax` (its flanges' ends there), else 0, and on reaching a stop the mass is put on it at
/// rest (`reinit` of `s` and `v`), where it stays until a force pulls it away.
component MassWithStopAndFriction extends PartialRigid {
    param smax = 25 [m] "right stop for the right end of the sliding mass";
    param smin = -25 [m] "left stop for the left end of the sliding mass";
    param v_small = 1e-3 [m/s] "relative velocity near to zero";
    param m = 1 [kg] "mass";
    param F_prop = 1 [N*s/m] "velocity dependent friction";
    param F_Coulomb = 5 [N] "constant friction: Coulomb force";
    param F_Stribeck = 10 [N] "Stribeck effect";
    param fexp = 2 [s/m] "exponential decay";
    const Boolean useHeatPort = false "= true, if the losses leave through heatPort, otherwise the port is unused (held at 293.15 K)";
    const Integer Unknown = 3 "value of mode is not known";
    const Integer Free = 2 "element is not active";
    const Integer Forward = 1 "v_relfric > 0 (forward sliding)";
    const Integer Stuck = 0 "v_relfric = 0 (forward sliding, locked or backward sliding)";
    const Integer Backward = -1 "v_relfric < 0 (backward sliding)";
    const unitAcceleration = 1 [m/s^2];
    const unitForce = 1 [N];
    var v [m/s] "absolute velocity of flange_a and flange_b",
        a [m/s^2] "absolute acceleration of flange_a and flange_b",
        v_relfric [m/s] "relative velocity between the frictional surfaces",
        a_relfric [m/s^2] "relative acceleration between the frictional surfaces",
        f [N] "friction force (positive, if directed against v)",
        f0 [N] "friction force for v = 0 and forward sliding",
        f0_max [N] "maximum friction force for v = 0 and locked",
        sa [1] "path parameter of the friction characteristic f = f(a_relfric)",
        lossPower [W] "power turned into heat", heatPort_T [K] "temperature of the heat port",
        heatPort_Q [W] "heat flow into the heat port";
    discrete Boolean free [1] "= true, if the frictional element is not active";
    discrete Boolean startForward [1] "= true, if v = 0 and start of forward sliding";
    discrete Boolean startBackward [1] "= true, if v = 0 and start of backward sliding";
    discrete Boolean locked [1] "= true, if v = 0 and not sliding";
    discrete Integer mode = Unknown [1] "mode of friction (-1: backward sliding, 0: stuck, 1: forward sliding, 2: inactive, 3: unknown)";
    discrete Integer stopped [1] "mode of the stop (-1: hard stop at smin, 0: no stop, 1: hard stop at smax)";
    pole heatPort = (heatPort_T, flow heatPort_Q) at bottom;
    state s, v;
    // the MSL's `initial()` here is `pre(mode) == Unknown`, true in the first round of the
    // start only: no flag stays set from the start until the first event
    startForward = pre(mode) == Stuck and (sa > f0_max/unitForce and s < smax - L/2
                   or pre(startForward) and sa > f0/unitForce and s < smax - L/2)
                   or pre(mode) == Backward and v_relfric > v_small
                   or pre(mode) == Unknown and v_relfric > 0;
    startBackward = pre(mode) == Stuck and (sa < -f0_max/unitForce and s > smin + L/2
                    or pre(startBackward) and sa < -f0/unitForce and s > smin + L/2)
                    or pre(mode) == Forward and v_relfric < -v_small
                    or pre(mode) == Unknown and v_relfric < 0;
    locked = not free and not (pre(mode) == Forward or startForward or pre(mode) == Backward
                               or startBackward);
    // `locked` as of the present mode, for the continuous equations: a round of the event
    // iteration then holds a stuck element (no start flag) at once, and never mixes the mode
    // it leaves with the branch of another
    fn lockedNow() = not free and not (pre(mode) == Forward or startForward
                                       or pre(mode) == Backward or startBackward);
    a_relfric/unitAcceleration = (if lockedNow() then 0 else if free then sa
        else if startForward then sa - f0_max/unitForce
        else if startBackward then sa + f0_max/unitForce
        else if pre(mode) == Forward then sa - f0_max/unitForce
        else sa + f0_max/unitForce);
    mode = (if free then Free
            else if (pre(mode) == Forward or pre(mode) == Free or startForward) and v_relfric > 0
                    and s < smax - L/2 then Forward
            else if (pre(mode) == Backward or pre(mode) == Free or startBackward)
                    and v_relfric < 0 and s > smin + L/2 then Backward
            else Stuck);
    f0 = F_Coulomb + F_Stribeck;
    f0_max = f0*1.001;
    free = f0 <= 0 and F_prop <= 0 and s > smin + L/2 and s < smax - L/2;
    v = der(s);
    a = der(v);
    v_relfric = v;
    a_relfric = a;
    0 = f_a + f_b - f - m*a;
    f = (if lockedNow() then sa*unitForce else if free then 0
         else if startForward then F_prop*v + F_Coulomb + F_Stribeck
         else if startBackward then F_prop*v - F_Coulomb - F_Stribeck
         else if pre(mode) == Forward then F_prop*v + F_Coulomb + F_Stribeck*exp(-fexp*abs(v))
         else F_prop*v - F_Coulomb - F_Stribeck*exp(-fexp*abs(v)));
    lossPower = f*v_relfric;
    0 = if useHeatPort then heatPort_Q + lossPower else heatPort_T - 293.15;
    stopped = (if s <= smin + L/2 then -1 else if s >= smax - L/2 then 1 else 0);
    when stopped != 0 {
        reinit(s, if stopped < 0 then smin + L/2 else smax - L/2);
        reinit(v, 0);
    }
}

// ---- sources ----------------------------------------------------------------------------------

/// A flange and a support for sources (the MSL's PartialElementaryOneFlangeAndSupport2): `s`
/// is the flange's position relative to the support, which takes the reaction, `support.f =
/// -flange.f`, where `useSupport`, and is otherwise grounded at 0. The sources below extend it.
component PartialElementaryOneFlangeAndSupport2 {
    const Boolean useSupport = false "= true, if the support flange is used, otherwise it is grounded at 0";
    var s [m] "distance between flange and support (= flange.s - support.s)",
        s_flange [m] "position of the flange", f_flange [N] "force into the flange",
        s_support [m] "position of the support", f_support [N] "force into the support";
    pole flange = (s_flange, flow f_flange) at right;
    pole support = (s_support, flow f_support) at bottom;
    s = s_flange - s_support;
    0 = if useSupport then f_support + f_flange else s_support;
}

/// A force at the flange (the MSL's PartialForce): `f = flange.f`, so a negative `f` pushes the
/// flange forward. The speed-dependent forces extend it.
component PartialForce extends PartialElementaryOneFlangeAndSupport2 {
    var f [N] "force into the flange (= flange.f)";
    f = f_flange;
}

/// A flange moved to the position `s_ref`, the input (the MSL's Sources.Position): with
/// `exact`, `s = s_ref`; otherwise through a critically damped second-order filter of
/// frequency `f_crit`, `a = ((s_ref - s)*w_crit - af*v)*(w_crit/bf)`, starting at `s_ref`.
component Position extends PartialElementaryOneFlangeAndSupport2 {
    const Boolean exact = false "= true, if the flange follows s_ref exactly, otherwise filtered";
    const af = 1.3617 "s coefficient of the Bessel filter";
    const bf = 0.6180 "s*s coefficient of the Bessel filter";
    param f_crit = 50 [Hz] "if not exact, critical frequency of the filter";
    param w_crit = 2*pi*f_crit [rad/s] "critical angular frequency";
    var v [m/s] "if not exact, velocity of the flange, else 0",
        a [m/s^2] "if not exact, acceleration of the flange, else 0",
        s_ref [m] "reference position of the flange, the input";
    init s = s_ref;
    0 = if exact then s - s_ref else v - der(s);
    0 = if exact then v else a - der(v);
    0 = if exact then a else a - ((s_ref - s)*w_crit - af*v)*(w_crit/bf);
}

/// A flange moved at the speed `v_ref`, the input (the MSL's Sources.Speed): with `exact`,
/// `v = v_ref`; otherwise through a first-order filter of frequency `f_crit`, `a = (v_ref -
/// v)*w_crit`, starting at `v_ref`; the position starts at 0.
component Speed extends PartialElementaryOneFlangeAndSupport2 {
    const Boolean exact = false "= true, if the flange follows v_ref exactly, otherwise filtered";
    param f_crit = 50 [Hz] "if not exact, critical frequency of the filter";
    param w_crit = 2*pi*f_crit [rad/s] "critical angular frequency";
    var v [m/s] "velocity of the flange", a [m/s^2] "if not exact, acceleration of the flange, else 0",
        v_ref [m/s] "reference velocity of the flange, the input";
    init s = 0;
    init v = v_ref;
    v = der(s);
    0 = if exact then v - v_ref else a - der(v);
    0 = if exact then a else a - (v_ref - v)*w_crit;
}

/// A flange moved with the acceleration `a_ref`, the input (the MSL's Sources.Accelerate):
/// `a = a_ref`, starting at rest at 0.
component Accelerate extends PartialElementaryOneFlangeAndSupport2 {
    var v [m/s] "velocity of the flange", a [m/s^2] "acceleration of the flange",
        a_ref [m/s^2] "acceleration of the flange, the input";
    init s = 0;
    init v = 0;
    v = der(s);
    a = der(v);
    a = a_ref;
}

/// A force between two flanges (the MSL's Sources.Force2): the input `f` with `flange_a.f = f`
/// and `flange_b.f = -f`.
component Force2 {
    var f [N] "driving force, the input", s_a [m] "position of flange a",
        f_a [N] "force into flange a", s_b [m] "position of flange b", f_b [N] "force into flange b";
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    f_a = f;
    f_b = -f;
}

/// A constant force, whatever the speed (the MSL's ConstantForce): `f = -f_constant`, pushing
/// the flange forward by `f_constant`.
component ConstantForce extends PartialForce {
    param f_constant [N] "nominal force (if negative, a load in the positive direction of motion)";
    f = -f_constant;
}

/// A constant speed, whatever the force (the MSL's ConstantSpeed): `v = der(s) = v_fixed`.
component ConstantSpeed extends PartialForce {
    param v_fixed [m/s] "fixed speed (if negative, the force acts as a load)";
    var v [m/s] "velocity of the flange relative to the support (= der(s))";
    v = der(s);
    v = v_fixed;
}

/// A force step (the MSL's ForceStep): `offsetForce` before `startTime`, `offsetForce +
/// stepForce` from then on, pushing the flange forward (`f = -offsetForce - stepForce`).
component ForceStep extends PartialForce {
    param stepForce = 1 [N] "height of the force step (if negative, a load)";
    param offsetForce = 0 [N] "offset of the force";
    param startTime = 0 [s] "force = offset for time < startTime";
    f = -offsetForce - (if time < startTime then 0 else stepForce);
}

/// A force of constant size against the motion, changing sign with the speed (the MSL's
/// SignForce): `f = -f_nominal*sgn(v)` with the sign regularized below `v0` by `reg`: 1 Exp
/// (`2/(1 + exp(-v/(0.01*v0))) - 1`, written as the equal `tanh(v/(0.02*v0))`), 2 Sine, 3
/// Linear, 4 CoSine (Modelica.Blocks.Types.Regularization).
component SignForce extends PartialForce {
    const Integer reg = 1 "regularization: 1 Exp, 2 Sine, 3 Linear, 4 CoSine";
    param f_nominal [N] "nominal force (if negative, a load)";
    param v0 = 0.1 [m/s] "regularization below v0";
    var v [m/s] "velocity of the flange relative to the support (= der(s))";
    v = der(s);
    f = -f_nominal*(if reg == 1 then tanh(v/(0.02*v0))
                    else if reg == 2 then (if abs(v) >= v0 then sign(v) else sin(pi/2*v/v0))
                    else if reg == 3 then (if abs(v) >= v0 then sign(v) else v/v0)
                    else (if abs(v) >= v0 then sign(v) else sign(v)*(1 - cos(pi/2*v/v0))));
}

/// A force proportional to the speed (the MSL's LinearSpeedDependentForce): `f = -f_nominal*
/// |v/v_nominal|`, or with `ForceDirection = false` `-f_nominal*v/v_nominal`.
component LinearSpeedDependentForce extends PartialForce {
    param f_nominal [N] "nominal force (if negative, a load in the positive direction of motion)";
    param Boolean ForceDirection = true "same direction of the force in both directions of motion";
    param v_nominal [m/s] "nominal speed";
    var v [m/s] "velocity of the flange relative to the support (= der(s))";
    v = der(s);
    f = (if ForceDirection then -f_nominal*abs(v/v_nominal) else -f_nominal*(v/v_nominal));
}

/// A force growing with the square of the speed (the MSL's QuadraticSpeedDependentForce):
/// `f = -f_nominal*(v/v_nominal)^2`, or with `ForceDirection = false` the signed
/// `-f_nominal*v*|v|/v_nominal^2`.
component QuadraticSpeedDependentForce extends PartialForce {
    param f_nominal [N] "nominal force (if negative, a load in the positive direction of motion)";
    param Boolean ForceDirection = true "same direction of the force in both directions of motion";
    param v_nominal [m/s] "nominal speed";
    var v [m/s] "velocity of the flange relative to the support (= der(s))";
    v = der(s);
    f = (if ForceDirection then -f_nominal*(v/v_nominal)^2 else -f_nominal*v*abs(v)/v_nominal^2);
}

// ---- sensors ----------------------------------------------------------------------------------

/// A speed sensor (the MSL's SpeedSensor): `v = der(flange.s)`, no force.
component SpeedSensor {
    var s [m] "position of the flange", v [m/s] "absolute velocity, the output",
        f [N] "force into the flange";
    pole flange = (s, flow f) at left;
    v = der(s);
    f = 0;
}

/// An acceleration sensor (the MSL's AccSensor): `v = der(flange.s)`, `a = der(v)`, no force.
component AccSensor {
    var s [m] "position of the flange", v [m/s] "absolute velocity",
        a [m/s^2] "absolute acceleration, the output", f [N] "force into the flange";
    pole flange = (s, flow f) at left;
    v = der(s);
    a = der(v);
    f = 0;
}

/// A force sensor between two flanges at one place (the MSL's ForceSensor): `f = flange_a.f =
/// -flange_b.f`.
component ForceSensor {
    var f [N] "force through the sensor (= flange_a.f), the output", s_a [m], f_a [N], s_b [m],
        f_b [N];
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    s_a = s_b;
    f_a = f;
    0 = f_a + f_b;
}

/// A power sensor between two flanges at one place (the MSL's PowerSensor): `power =
/// flange_a.f*der(flange_a.s)`, the power that flows in at flange a.
component PowerSensor {
    var power [W] "power flowing in at flange a, the output", s_a [m], f_a [N], s_b [m], f_b [N];
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    s_a = s_b;
    0 = f_a + f_b;
    power = f_a*der(s_a);
}

/// The velocity, force and power between two flanges at one place (the MSL's MultiSensor):
/// `f = flange_a.f`, `v = der(flange_a.s)`, `power = f*v`.
component MultiSensor {
    var power [W] "power flowing in at flange a", f [N] "force through the sensor (= flange_a.f)",
        v [m/s] "absolute velocity of the flanges", s_a [m], f_a [N], s_b [m], f_b [N];
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    s_a = s_b;
    0 = f_a + f_b;
    f = f_a;
    v = der(s_a);
    power = f*v;
}

/// The relative position of two flanges (the MSL's RelPositionSensor): `s_rel = flange_b.s -
/// flange_a.s`, no force.
component RelPositionSensor {
    var s_rel [m] "relative position (= flange_b.s - flange_a.s), the output", s_a [m], f_a [N],
        s_b [m], f_b [N];
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    s_rel = s_b - s_a;
    0 = f_a + f_b;
    0 = f_a;
}

/// The relative velocity of two flanges (the MSL's RelSpeedSensor): `v_rel = der(flange_b.s -
/// flange_a.s)`, no force.
component RelSpeedSensor {
    var s_rel [m] "relative position (= flange_b.s - flange_a.s)",
        v_rel [m/s] "relative velocity (= der(s_rel)), the output", s_a [m], f_a [N], s_b [m],
        f_b [N];
    pole flange_a = (s_a, flow f_a) at left;
    pole flange_b = (s_b, flow f_b) at right;
    s_rel = s_b - s_a;
    v_rel = der(s_rel);
    0 = f_a + f_b;
    0 = f_a;
}
