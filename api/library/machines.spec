// Electrical machines: an electrical and a rotational side joined by their air gap.

package machines;

import electrical;
import rotational;

/// The electromechanical converter of a DC machine (Modelica's EMF): the induced voltage
/// `v = k*w`, the torque on the flange `k*i`; the housing takes the reaction.
component EMF {
    param k = 1 [V*s/rad] "transformation coefficient (flux linkage)";
    var v [V] "induced voltage", i [A] "current from p to n", v_p [V], i_p [A], v_n [V], i_n [A],
        phi [rad] "angle of the flange", w [rad/s] "angular velocity",
        tau [N*m] "torque into the flange";
    pole p = (v_p, flow i_p);
    pole n = (v_n, flow i_n);
    pole flange = (phi, flow tau);
    v = v_p - v_n;
    i = i_p;
    i_p + i_n = 0;
    w = der(phi);
    v = k*w;
    tau = -k*i;
}

/// A DC machine excited by permanent magnets (Modelica's DC_PermanentMagnet without losses):
/// the armature's resistance `ra` and inductance `la` in series with the air gap, whose flux
/// linkage follows from the nominal point, `psi = (VaNominal - Ra*IaNominal)/wNominal`, and
/// the rotor's inertia on the shaft.
component DC_PermanentMagnet {
    param VaNominal = 100 [V] "nominal armature voltage";
    param IaNominal = 100 [A] "nominal armature current";
    param wNominal = 1425*2*pi/60 [rad/s] "nominal speed";
    param Ra = 0.05 [Ohm] "armature resistance";
    param La = 0.0015 [H] "armature inductance";
    param Jr = 0.15 [kg*m^2] "rotor inertia";
    param psi = (VaNominal - Ra*IaNominal)/wNominal [V*s/rad] "flux linkage of the magnets";
    var v_ap [V], i_ap [A] "current into the positive pin", v_an [V], i_an [A],
        phi [rad], tau_flange [N*m], ia [A] "armature current",
        wMechanical [rad/s] "speed of the shaft", tauElectrical [N*m] "air-gap torque";
    pole pin_ap = (v_ap, flow i_ap);
    pole pin_an = (v_an, flow i_an);
    pole flange = (phi, flow tau_flange);
    electrical.Resistor ra(R = Ra);
    electrical.Inductor la(L = La);
    EMF airGap(k = psi);
    rotational.Inertia inertiaRotor(J = Jr);
    connect(pin_ap, ra.p);
    connect(ra.n, la.p);
    connect(la.n, airGap.p);
    connect(airGap.n, pin_an);
    connect(airGap.flange, inertiaRotor.flange_a);
    connect(inertiaRotor.flange_b, flange);
    ia = la.i;
    wMechanical = inertiaRotor.w;
    tauElectrical = psi*ia;
}
