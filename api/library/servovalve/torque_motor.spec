package servovalve;

/// TM: torque motor with flapper. In: voltage `U`, feedback force `Fz`, jet torque `Thd`.
/// Out: current `I`, armature angle `th1`, flexure-tube displacement `x1`.
/// The geometry it shares with NF and SP (E, ltu, l1, l2, dtu, ds) comes from the servovalve.
component TorqueMotor {
    param ctm = 10 [N*m/rad]        "angular stiffness of the magnet spring";
    param ktm = 3 [N*m/A]           "moment coefficient of the torque motor";
    param R = 200 [Ohm]             "resistance of the coil circuit";
    param L = 0.05 [H]              "inductance of the coil circuit";
    param bvr = 0.1 [N*m*s/rad]     "viscous angular resistance of the armature";
    param Itm = 2e-7 [kg*m^2]       "moment of inertia of the armature";
    param Imfl = 3e-7 [kg*m^2]      "moment of inertia of the flapper, reduced to the TM axis";
    param koe = 2.3 [V*s/rad]       "back-EMF coefficient";
    param Imax = 5e-2 [A]           "rated current (for reference; not a limit of the model)";
    param E [Pa]                    "modulus of elasticity of the flexure tube";
    param ltu [m]                   "flexure tube length";
    param dtu [m]                   "flexure tube outer diameter";
    param ds [m]                    "flexure tube inner diameter";
    param l1 [m]                    "distance between the armature and the nozzle axis";
    param l2 [m]                    "distance between the nozzle axis and the spring end";

    var U [V]           "input voltage",
        Fz [N]          "feedback force of the spring on the flapper",
        Thd [N*m]       "torque of the fluid jets on the flapper",
        I [A]           "coil current",
        om [rad/s]      "armature angular velocity",
        th1 [rad]       "armature angle",
        x1 [m]          "horizontal bending displacement of the flexure tube",
        Uin [V]         "voltage across the coil less the back EMF",
        Jtu [m^4]       "bending moment of inertia of the flexure tube",
        ctu [N*m/rad]   "angular bending stiffness of the flexure tube";
    pole nf = (th1, Thd);
    pole sp = (th1, x1, Fz);

    Jtu = pi*dtu^4/64*(1 - (ds/dtu)^4);
    ctu = 2*E*Jtu/ltu;
    Uin = U - koe*om;
    der(I) = (Uin - R*I)/L;
    der(om) = ((ktm*I - ltu*Fz - Thd)/2 - bvr*om - (ctu - ctm)*th1)/(Itm + Imfl);
    der(th1) = om;
    x1 = ltu^2/(3*E*Jtu)*(ktm*I - Fz*ltu - Thd);
}
