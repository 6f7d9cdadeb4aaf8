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
    pole flange_a = (s_a, flow f_a);
    pole flange_b = (s_b, flow f_b);
    s_a = s - L/2;
    s_b = s + L/2;
    v = der(s);
    a = der(v);
    m*a = f_a + f_b;
}

/// Two flanges joined by a compliant element (Modelica's PartialCompliant): the relative
/// position and one force, `f` into flange b and out of flange a. The elements below extend it.
component Compliant {
    var s_rel [m] "relative position, flange_b - flange_a", f [N] "force in the element",
        s_a [m], f_a [N], s_b [m], f_b [N];
    pole flange_a = (s_a, flow f_a);
    pole flange_b = (s_b, flow f_b);
    s_rel = s_b - s_a;
    f_b = f;
    f_a = -f;
}

/// A linear spring: `f = c*(s_rel - s_rel0)`.
component Spring extends Compliant {
    param c = 1 [N/m] "spring constant";
    param s_rel0 = 0 [m] "unstretched length";
    f = c*(s_rel - s_rel0);
}

/// A linear damper: `f = d*v_rel`; its relative position is preferred as a state.
component Damper extends Compliant {
    param d = 0 [N*s/m] "damping constant";
    var v_rel [m/s] "relative velocity";
    state s_rel;
    v_rel = der(s_rel);
    f = d*v_rel;
}

/// A spring and a damper in parallel: `f = c*(s_rel - s_rel0) + d*v_rel`.
component SpringDamper extends Compliant {
    param c = 1 [N/m] "spring constant";
    param d = 0 [N*s/m] "damping constant";
    param s_rel0 = 0 [m] "unstretched length";
    var v_rel [m/s] "relative velocity";
    state s_rel;
    v_rel = der(s_rel);
    f = c*(s_rel - s_rel0) + d*v_rel;
}

/// A spring-damper with play: no force while `|s_rel - s_rel0| < b/2`, a spring and a damper
/// on contact; the damping force never pulls the flanges together (Modelica's ElastoGap pair,
/// ElastoBacklash). The contacts are events.
component ElastoBacklash extends Compliant {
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

/// A force source: `f` drives the flange, the support takes the reaction.
component Force {
    var f [N] "driving force, the input", s [m], f_flange [N], s_s [m], f_s [N];
    pole flange = (s, flow f_flange);
    pole support = (s_s, flow f_s);
    f_flange = -f;
    f_s = f;
}

/// A force source without support (the housing takes the reaction): `f` drives the flange.
component ForceFixed {
    var f [N] "driving force, the input", s [m], f_flange [N];
    pole flange = (s, flow f_flange);
    f_flange = -f;
}

/// A position sensor: `s` of the flange, no force.
component PositionSensor {
    var s [m] "position, the output", f [N];
    pole flange = (s, flow f);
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
