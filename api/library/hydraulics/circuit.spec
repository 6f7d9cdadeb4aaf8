// Hydraulic circuit elements with summing connections: ports carry the (gauge) pressure and, as
// a flow, the volumetric flow rate that enters the element there. (The servovalve's own elements
// above connect by equal poles, as in the paper.)

package hydraulics;

import translational;

/// An oil volume with compressibility: `der(p) = B/V*q`, `q` the sum of the flows into it.
component Volume {
    param V = 1e-4 [m^3] "volume";
    param B = 1.4e9 [Pa] "bulk modulus of the oil";
    param p_start = 0 [Pa] "pressure at the start";
    var p [Pa] "pressure", q [m^3/s] "net flow into the volume";
    pole port = (p, flow q);
    der(p) = B/V*q;
    init p = p_start;
}

/// A source of constant pressure, such as a pump with a relief valve: `p = p0` whatever it
/// delivers.
component PressureSource {
    param p0 = 2.1e7 [Pa] "pressure";
    var p [Pa], q [m^3/s] "flow into the source (negative: delivered)";
    pole port = (p, flow q);
    p = p0;
}

/// A source of constant flow, such as a fixed-displacement pump: it delivers `Q` into the port
/// whatever the pressure.
component FlowSource {
    param Q = 1e-4 [m^3/s] "flow delivered";
    var p [Pa], q [m^3/s] "flow into the source (-Q)";
    pole port = (p, flow q);
    q = -Q;
}

/// The tank: a port held at the tank pressure.
component Tank {
    param p0 = 0 [Pa] "tank pressure";
    var p [Pa], q [m^3/s] "flow into the tank";
    pole port = (p, flow q);
    p = p0;
}

/// A sharp-edged orifice in turbulent flow: `q = Cd*A*sqrt(2*dp/rho)` with the sign of `dp`;
/// below `dp_lin` the root turns linear, so that the law stays smooth through `dp = 0`.
fn orifice(Cd, A, rho, dp, dp_lin) = Cd*A*sqrt(2/rho)*dp/(dp*dp + dp_lin*dp_lin)^0.25;

/// The four metering edges of a four-way spool valve between supply P, tank T and the load
/// ports A and B, opened by the spool position `z`: P-A and B-T open as `z` grows, P-B and A-T
/// as it falls. Each edge's area is `w*(u0 ± z)` while positive (`u0` > 0 underlap, < 0
/// overlap) plus a leakage area, its flow that of a turbulent orifice.
component SpoolValve4 {
    param w = 0.5*pi*8e-3 [m] "area gradient of an edge (the part of the spool's circumference)";
    param u0 = 2e-6 [m] "underlap of each edge (negative: overlap)";
    param Cd = 0.61 "discharge coefficient of the edges";
    param rho = 853 [kg/m^3] "density of the oil (HLP32 at 40 degC, as the servovalve's Oil at 0 Pa)";
    param A_leak = 1e-10 [m^2] "leakage area of a closed edge";
    param dp_lin = 1e4 [Pa] "pressure drop below which the orifice law turns linear";
    var z [m] "spool position, the input",
        p_P [Pa], q_P [m^3/s] "flow into P", p_T [Pa], q_T [m^3/s] "flow into T",
        p_A [Pa], q_A [m^3/s] "flow into A", p_B [Pa], q_B [m^3/s] "flow into B",
        A_PA [m^2] "area of edge P-A", A_AT [m^2] "area of edge A-T",
        A_PB [m^2] "area of edge P-B", A_BT [m^2] "area of edge B-T",
        q_PA [m^3/s] "flow P to A", q_AT [m^3/s] "flow A to T",
        q_PB [m^3/s] "flow P to B", q_BT [m^3/s] "flow B to T";
    pole P = (p_P, flow q_P);
    pole T = (p_T, flow q_T);
    pole A = (p_A, flow q_A);
    pole B = (p_B, flow q_B);
    A_PA = w*max(u0 + z, 0) + A_leak;
    A_BT = w*max(u0 + z, 0) + A_leak;
    A_PB = w*max(u0 - z, 0) + A_leak;
    A_AT = w*max(u0 - z, 0) + A_leak;
    q_PA = orifice(Cd, A_PA, rho, p_P - p_A, dp_lin);
    q_AT = orifice(Cd, A_AT, rho, p_A - p_T, dp_lin);
    q_PB = orifice(Cd, A_PB, rho, p_P - p_B, dp_lin);
    q_BT = orifice(Cd, A_BT, rho, p_B - p_T, dp_lin);
    q_P = q_PA + q_PB;
    q_T = -q_AT - q_BT;
    q_A = q_AT - q_PA;
    q_B = q_BT - q_PB;
}

/// A double-acting cylinder: piston areas `A_a` and `A_b`, chambers of dead volume `V0` plus the
/// swept volume, each with the compressibility of the oil; the rod's flange carries the piston
/// position `s` (0 at the a end) and the force; the piston mass `m`, viscous friction `d`, and
/// end stops at 0 and `stroke` (stiff contacts, events).
component Cylinder {
    param A_a = 8.77e-4 [m^2] "piston area of chamber a";
    param A_b = 8.77e-4 [m^2] "piston area of chamber b (annulus)";
    param stroke = 0.2 [m] "stroke";
    param V0 = 2e-5 [m^3] "dead volume of each chamber, with its line";
    param B = 1.4e9 [Pa] "bulk modulus of the oil";
    param m = 2 [kg] "mass of the piston and rod";
    param d = 200 [N*s/m] "viscous friction";
    param c_stop = 1e8 [N/m] "stiffness of the end stops";
    param d_stop = 1e5 [N*s/m] "damping of the end stops";
    param s_start = 0.1 [m] "piston position at the start";
    param pa_start = 0 [Pa] "pressure in chamber a at the start";
    param pb_start = 0 [Pa] "pressure in chamber b at the start";
    var s [m] "piston position", v [m/s] "piston velocity", p_a [Pa] "pressure in chamber a",
        q_a [m^3/s] "flow into chamber a", p_b [Pa] "pressure in chamber b",
        q_b [m^3/s] "flow into chamber b", F_stop [N] "force of the end stops on the piston",
        s_f [m], f [N] "force into the rod's flange";
    pole a = (p_a, flow q_a);
    pole b = (p_b, flow q_b);
    pole flange = (s_f, flow f);
    s_f = s;
    v = der(s);
    der(p_a) = B/(V0 + A_a*s)*(q_a - A_a*v);
    der(p_b) = B/(V0 + A_b*(stroke - s))*(q_b + A_b*v);
    F_stop = (if s < 0 then -c_stop*s - d_stop*v
              else if s > stroke then -c_stop*(s - stroke) - d_stop*v else 0);
    m*der(v) = p_a*A_a - p_b*A_b - d*v + F_stop + f;
    init s = s_start;
    init v = 0;
    init p_a = pa_start;
    init p_b = pb_start;
}

/// A straight pipe of N lumped segments: each a volume (the capacitance `l*A/B` of its oil) at
/// its inlet, then the inertance `rho*l/A` and the laminar resistance `128*eta*l/(pi*d^4)` of its
/// length `l = L/N`. Port a is a pressure node, port b the end of the last segment's flow.
component Pipeline {
    const N = 4 "number of segments";
    param L = 1 [m] "length";
    param d = 0.01 [m] "inner diameter";
    param B = 1.4e9 [Pa] "bulk modulus of the oil";
    param rho = 853 [kg/m^3] "density of the oil (HLP32 at 40 degC, as the servovalve's Oil at 0 Pa)";
    param nu = 32e-6 [m^2/s] "kinematic viscosity of the oil";
    param p_start = 0 [Pa] "pressure along the pipe at the start";
    param A = pi*d^2/4 [m^2] "cross-section";
    param C = L/N*A/B [m^3/Pa] "capacitance of a segment";
    param I = rho*L/N/A [kg/m^4] "inertance of a segment";
    param R = 128*rho*nu*L/N/(pi*d^4) [kg/(m^4*s)] "laminar resistance of a segment";
    var p_a [Pa], q_a [m^3/s] "flow into port a", p_b [Pa], q_b [m^3/s] "flow into port b",
        p[N] [Pa] "pressure at each segment's inlet", q[N] [m^3/s] "flow through each segment";
    pole a = (p_a, flow q_a) at left;
    pole b = (p_b, flow q_b) at right;
    p_a = p[1];
    C*der(p[1]) = q_a - q[1];
    for k in 2:N { C*der(p[k]) = q[k - 1] - q[k]; }
    for k in 1:N - 1 { I*der(q[k]) = p[k] - p[k + 1] - R*q[k]; }
    I*der(q[N]) = p[N] - p_b - R*q[N];
    q_b = -q[N];
    init p = p_start;
    init q = 0;
}
