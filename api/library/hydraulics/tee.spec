package hydraulics;

/// Tee coupling (interface element): three passages at one pressure. The trunk carries the sum
/// of the branch flows: a split when the fluid enters by the trunk, a junction when it leaves by it.
component Tee {
    var p [Pa]           "pressure in the tee",
        q_trunk [m^3/s]  "flow in the trunk",
        q1 [m^3/s]       "flow in the first branch",
        q2 [m^3/s]       "flow in the second branch";
    pole trunk = (p, q_trunk);
    pole branch1 = (p, q1);
    pole branch2 = (p, q2);

    q_trunk = q1 + q2;
}

/// A closed end, such as a spool end chamber at rest: no flow, the pressure is only measured.
component Cap {
    var p [Pa]      "pressure at the closed end",
        q [m^3/s]   "flow into it (none)";
    pole a = (p, q);

    q = 0;
}
