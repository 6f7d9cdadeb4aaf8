package hydraulics;

import "oil.spec";

/// Nozzle-flapper orifice: the resistor law with the curtain area `Ac = pi*dnoz*gap` of the jet
/// between the nozzle rim and the flapper. The law holds only while the gap is open.
/// Poles: `a = (p_in, q)` in the nozzle, `b = (p_out, q)` in the flapper chamber.
component Nozzle {
    param dnoz [m]      "nozzle diameter";
    param lrn [m]       "length of the fluid jet, for the laminar resistance";
    param munoz = 0.65  "discharge coefficient";
    param AL = 75       "laminar friction coefficient";
    var gap [m]             "distance between the nozzle rim and the flapper",
        p_in [Pa]           "pressure in the nozzle",
        p_out [Pa]          "pressure in the flapper chamber",
        q [m^3/s]           "volumetric flow rate out of the nozzle",
        Ac [m^2]            "curtain area",
        Rq [kg/m^7]         "square (turbulent) resistance",
        RL [kg/(m^4*s)]     "linear (laminar) resistance";
    pole a = (p_in, q) at left;
    pole b = (p_out, q) at right;

    Oil oil;
    oil.p = p_in;

    assert dnoz > 0 "the nozzle diameter must be positive";
    Ac = pi*dnoz*gap;
    Rq = oil.rho/2/(munoz*Ac)^2;
    RL = AL*lrn*oil.nue*oil.rho*pi/Ac^2/8;
    p_in - p_out = RL*q + Rq*q*abs(q);
}
