package hydraulics;

import "oil.spec";

/// Hydraulic resistor: laminar plus turbulent pressure drop, `p_in - p_out = RL*q + Rq*q*|q|`,
/// with the fluid's density and viscosity at the upstream pressure `p_in`.
/// Poles: `a = (p_in, q)` upstream, `b = (p_out, q)` downstream; `q` flows from a to b.
component Resistor {
    param d [m]         "diameter of the passage";
    param lr [m]        "length of the fluid jet, for the laminar resistance";
    param mu = 0.7      "discharge coefficient";
    param AL = 75       "laminar friction coefficient";
    var p_in [Pa]           "upstream pressure",
        p_out [Pa]          "downstream pressure",
        q [m^3/s]           "volumetric flow rate, from a to b",
        Ar [m^2]            "passage area",
        Rq [kg/m^7]         "square (turbulent) resistance",
        RL [kg/(m^4*s)]     "linear (laminar) resistance";
    pole a = (p_in, q) at left;
    pole b = (p_out, q) at right;

    Oil oil;
    oil.p = p_in;

    assert d > 0 "the diameter of a resistor must be positive";
    assert lr > 0 "the jet length of a resistor must be positive";
    Ar = pi*d^2/4;
    Rq = oil.rho/2/(mu*Ar)^2;
    RL = AL*lr*oil.nue*oil.rho*pi/Ar^2/8;
    p_in - p_out = RL*q + Rq*q*abs(q);
}
