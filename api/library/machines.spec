// Electrical machines: an electrical and a rotational side joined by their air gap
// (Modelica.Electrical.Machines). The DC machines have the MSL's nominal-value parameters and
// defaults; of the MSL's losses they have the copper losses of their windings (the friction,
// core, stray load and brush losses are zero there by default and are not written), and of its
// thermal port the heat ports of those windings, used where `useThermalPort`; without, the
// windings are at their operational temperatures. The stator is fixed (no `useSupport`), and
// the machines are not quasi-static.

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
    pole p = (v_p, flow i_p) at top;
    pole n = (v_n, flow i_n) at bottom;
    pole flange = (phi, flow tau) at right;
    v = v_p - v_n;
    i = i_p;
    i_p + i_n = 0;
    w = der(phi);
    v = k*w;
    tau = -k*i;
}

/// The linear air gap of an electrically excited DC machine (the MSL's
/// BasicMachines.Components.AirGapDC): the excitation flux `psi_e = Le*ie`, the voltage
/// `vei = der(psi_e) + Lesigma*der(ie)` across the excitation pins (the stray inductance, a
/// separate inductor in the MSL, written here so that it may be 0), the induced armature
/// voltage `vai = turnsRatio*psi_e*w` and the torque `tauElectrical = turnsRatio*psi_e*ia` on
/// the flange; the housing takes the reaction.
component AirGapDC {
    param turnsRatio = 1 [1] "ratio of armature turns over excitation turns";
    param Le = 1 [H] "excitation inductance (its main part)";
    param Lesigma = 0 [H] "stray inductance of the excitation";
    var vai [V] "induced armature voltage", ia [A] "armature current",
        vei [V] "voltage across the excitation", ie [A] "excitation current",
        psi_e [Wb] "excitation flux", w [rad/s] "angular velocity",
        tauElectrical [N*m] "electrical torque", v_ap [V], i_ap [A], v_an [V], i_an [A],
        v_ep [V], i_ep [A], v_en [V], i_en [A], phi [rad] "angle of the flange",
        tau [N*m] "torque into the flange";
    pole pin_ap = (v_ap, flow i_ap);
    pole pin_an = (v_an, flow i_an);
    pole pin_ep = (v_ep, flow i_ep);
    pole pin_en = (v_en, flow i_en);
    pole flange = (phi, flow tau);
    vai = v_ap - v_an;
    ia = i_ap;
    ia = -i_an;
    vei = v_ep - v_en;
    ie = i_ep;
    ie = -i_en;
    psi_e = Le*ie;
    vei = (Le + Lesigma)*der(ie);
    w = der(phi);
    vai = turnsRatio*psi_e*w;
    tauElectrical = turnsRatio*psi_e*ia;
    tau = -tauElectrical;
}

/// A DC machine excited by permanent magnets (the MSL's DCMachines.DC_PermanentMagnet): the
/// armature resistance `ra` (`Ra` at `TaRef`, with `alpha20a`) and inductance `la` in series
/// with the air gap, whose flux linkage follows from the nominal point,
/// `psi = (VaNominal - Ra(TaNominal)*IaNominal)/wNominal`, and the rotor's inertia on the
/// shaft. At `va` it runs without load at `va/psi` and holds `psi*va/Ra` at standstill.
component DC_PermanentMagnet {
    param VaNominal = 100 [V] "nominal armature voltage";
    param IaNominal = 100 [A] "nominal armature current (> 0: motor, < 0: generator)";
    param wNominal = 1425*2*pi/60 [rad/s] "nominal speed";
    param TaNominal = 293.15 [K] "nominal armature temperature";
    param Ra = 0.05 [Ohm] "armature resistance at TaRef";
    param TaRef = 293.15 [K] "reference temperature of the armature resistance";
    param alpha20a = 0 [1/K] "temperature coefficient of the armature resistance at 20 degC";
    param La = 0.0015 [H] "armature inductance";
    param Jr = 0.15 [kg*m^2] "rotor's moment of inertia";
    param TaOperational = 293.15 [K] "operational armature temperature";
    const Boolean useThermalPort = false "enable the heat port of the armature";
    param alphaRef = alpha20a/(1 + alpha20a*(TaRef - 293.15)) [1/K]
        "temperature coefficient of the armature resistance at TaRef";
    param ViNominal = VaNominal - Ra*(1 + alphaRef*(TaNominal - TaRef))*IaNominal [V]
        "nominal induced voltage";
    param psi = ViNominal/wNominal [V*s/rad] "flux linkage of the magnets";
    var v_ap [V], i_ap [A] "current into the positive pin", v_an [V], i_an [A],
        phi [rad], tau_flange [N*m], va [V] "armature voltage", ia [A] "armature current",
        wMechanical [rad/s] "speed of the shaft", tauElectrical [N*m] "air-gap torque",
        tauShaft [N*m] "shaft torque", Ta [K] "temperature of the armature heat port",
        Qa [W] "heat flow into the machine at the armature heat port";
    assert ViNominal > 0 "VaNominal has to be > Ra*IaNominal";
    pole pin_ap = (v_ap, flow i_ap) at top;
    pole pin_an = (v_an, flow i_an) at top;
    pole flange = (phi, flow tau_flange) at right;
    pole heatPortArmature = (Ta, flow Qa) at bottom;
    electrical.Resistor ra(R = Ra, T_ref = TaRef, alpha = alphaRef, useHeatPort = useThermalPort,
                           T = TaOperational);
    electrical.Inductor la(L = La);
    EMF airGap(k = psi);
    rotational.Inertia inertiaRotor(J = Jr);
    connect(pin_ap, ra.p);
    connect(ra.n, la.p);
    connect(la.n, airGap.p);
    connect(airGap.n, pin_an);
    connect(airGap.flange, inertiaRotor.flange_a);
    connect(inertiaRotor.flange_b, flange);
    connect(ra.heatPort, heatPortArmature);
    va = v_ap - v_an;
    ia = la.i;
    wMechanical = inertiaRotor.w;
    tauElectrical = psi*ia;
    tauShaft = -tau_flange;
}

/// A shunt or separately excited DC machine (the MSL's DCMachines.DC_ElectricalExcited): the
/// armature as in DC_PermanentMagnet; the excitation between pin_ep and pin_en, its resistance
/// `re` (`Re` at `TeRef`, with `alpha20e`) in series with the air gap's excitation of the
/// inductance `Le` (the share `sigmae` of it stray). The air gap's `turnsRatio` follows from
/// the nominal point, `(VaNominal - Ra(TaNominal)*IaNominal)/(wNominal*Le*(1 - sigmae)*IeNominal)`.
component DC_ElectricalExcited {
    param VaNominal = 100 [V] "nominal armature voltage";
    param IaNominal = 100 [A] "nominal armature current (> 0: motor, < 0: generator)";
    param wNominal = 1425*2*pi/60 [rad/s] "nominal speed";
    param TaNominal = 293.15 [K] "nominal armature temperature";
    param Ra = 0.05 [Ohm] "armature resistance at TaRef";
    param TaRef = 293.15 [K] "reference temperature of the armature resistance";
    param alpha20a = 0 [1/K] "temperature coefficient of the armature resistance at 20 degC";
    param La = 0.0015 [H] "armature inductance";
    param Jr = 0.15 [kg*m^2] "rotor's moment of inertia";
    param TaOperational = 293.15 [K] "operational armature temperature";
    param IeNominal = 1 [A] "nominal excitation current";
    param Re = 100 [Ohm] "field excitation resistance at TeRef";
    param TeRef = 293.15 [K] "reference temperature of the excitation resistance";
    param alpha20e = 0 [1/K] "temperature coefficient of the excitation resistance at 20 degC";
    param Le = 1 [H] "total field excitation inductance";
    param sigmae = 0 [1] "stray fraction of the total excitation inductance";
    param TeOperational = 293.15 [K] "operational (shunt) excitation temperature";
    const Boolean useThermalPort = false "enable the heat ports of the windings";
    param alphaRef = alpha20a/(1 + alpha20a*(TaRef - 293.15)) [1/K]
        "temperature coefficient of the armature resistance at TaRef";
    param alphaRefe = alpha20e/(1 + alpha20e*(TeRef - 293.15)) [1/K]
        "temperature coefficient of the excitation resistance at TeRef";
    param ViNominal = VaNominal - Ra*(1 + alphaRef*(TaNominal - TaRef))*IaNominal [V]
        "nominal induced voltage";
    param Lme = Le*(1 - sigmae) [H] "main part of the excitation inductance";
    param turnsRatio = ViNominal/(wNominal*Lme*IeNominal) [1]
        "ratio of armature turns over excitation turns";
    var v_ap [V], i_ap [A] "current into the positive armature pin", v_an [V], i_an [A],
        v_ep [V], i_ep [A] "current into the positive excitation pin", v_en [V], i_en [A],
        phi [rad], tau_flange [N*m], va [V] "armature voltage", ia [A] "armature current",
        ve [V] "field excitation voltage", ie [A] "field excitation current",
        wMechanical [rad/s] "speed of the shaft", tauElectrical [N*m] "air-gap torque",
        tauShaft [N*m] "shaft torque", Ta [K] "temperature of the armature heat port",
        Qa [W] "heat flow into the machine at the armature heat port",
        Te [K] "temperature of the excitation heat port",
        Qe [W] "heat flow into the machine at the excitation heat port";
    assert ViNominal > 0 "VaNominal has to be > Ra*IaNominal";
    pole pin_ap = (v_ap, flow i_ap) at top;
    pole pin_an = (v_an, flow i_an) at top;
    pole pin_ep = (v_ep, flow i_ep) at left;
    pole pin_en = (v_en, flow i_en) at left;
    pole flange = (phi, flow tau_flange) at right;
    pole heatPortArmature = (Ta, flow Qa) at bottom;
    pole heatPortExcitation = (Te, flow Qe) at bottom;
    electrical.Resistor ra(R = Ra, T_ref = TaRef, alpha = alphaRef, useHeatPort = useThermalPort,
                           T = TaOperational);
    electrical.Inductor la(L = La);
    electrical.Resistor re(R = Re, T_ref = TeRef, alpha = alphaRefe, useHeatPort = useThermalPort,
                           T = TeOperational);
    AirGapDC airGapDC(turnsRatio = turnsRatio, Le = Lme, Lesigma = Le*sigmae);
    rotational.Inertia inertiaRotor(J = Jr);
    connect(pin_ap, ra.p);
    connect(ra.n, la.p);
    connect(la.n, airGapDC.pin_ap);
    connect(airGapDC.pin_an, pin_an);
    connect(pin_ep, re.p);
    connect(re.n, airGapDC.pin_ep);
    connect(airGapDC.pin_en, pin_en);
    connect(airGapDC.flange, inertiaRotor.flange_a);
    connect(inertiaRotor.flange_b, flange);
    connect(ra.heatPort, heatPortArmature);
    connect(re.heatPort, heatPortExcitation);
    va = v_ap - v_an;
    ia = la.i;
    ve = v_ep - v_en;
    ie = i_ep;
    wMechanical = inertiaRotor.w;
    tauElectrical = airGapDC.tauElectrical;
    tauShaft = -tau_flange;
}

/// A series excited DC machine (the MSL's DCMachines.DC_SeriesExcited): the armature as in
/// DC_PermanentMagnet, the series excitation between pin_ep and pin_en as in
/// DC_ElectricalExcited (connect them in series with the armature), its defaults those of a
/// series winding; `turnsRatio = (VaNominal - (Ra(TaNominal) + Re(TeNominal))*IaNominal)
/// /(wNominal*Le*(1 - sigmae)*abs(IaNominal))`, so the torque grows with the square of the
/// current.
component DC_SeriesExcited {
    param VaNominal = 100 [V] "nominal armature voltage";
    param IaNominal = 100 [A] "nominal armature current (> 0: motor, < 0: generator)";
    param wNominal = 1410*2*pi/60 [rad/s] "nominal speed";
    param TaNominal = 293.15 [K] "nominal armature temperature";
    param Ra = 0.05 [Ohm] "armature resistance at TaRef";
    param TaRef = 293.15 [K] "reference temperature of the armature resistance";
    param alpha20a = 0 [1/K] "temperature coefficient of the armature resistance at 20 degC";
    param La = 0.0015 [H] "armature inductance";
    param Jr = 0.15 [kg*m^2] "rotor's moment of inertia";
    param TaOperational = 293.15 [K] "operational armature temperature";
    param Re = 0.01 [Ohm] "series excitation resistance at TeRef";
    param TeRef = 293.15 [K] "reference temperature of the excitation resistance";
    param alpha20e = 0 [1/K] "temperature coefficient of the excitation resistance at 20 degC";
    param Le = 0.0005 [H] "total field excitation inductance";
    param sigmae = 0 [1] "stray fraction of the total excitation inductance";
    param TeNominal = 293.15 [K] "nominal series excitation temperature";
    param TeOperational = 293.15 [K] "operational series excitation temperature";
    const Boolean useThermalPort = false "enable the heat ports of the windings";
    param alphaRef = alpha20a/(1 + alpha20a*(TaRef - 293.15)) [1/K]
        "temperature coefficient of the armature resistance at TaRef";
    param alphaRefe = alpha20e/(1 + alpha20e*(TeRef - 293.15)) [1/K]
        "temperature coefficient of the excitation resistance at TeRef";
    param ViNominal = VaNominal - (Ra*(1 + alphaRef*(TaNominal - TaRef))
                                   + Re*(1 + alphaRefe*(TeNominal - TeRef)))*IaNominal [V]
        "nominal induced voltage";
    param Lme = Le*(1 - sigmae) [H] "main part of the excitation inductance";
    param turnsRatio = ViNominal/(wNominal*Lme*abs(IaNominal)) [1]
        "ratio of armature turns over excitation turns";
    var v_ap [V], i_ap [A] "current into the positive armature pin", v_an [V], i_an [A],
        v_ep [V], i_ep [A] "current into the positive excitation pin", v_en [V], i_en [A],
        phi [rad], tau_flange [N*m], va [V] "armature voltage", ia [A] "armature current",
        ve [V] "field excitation voltage", ie [A] "field excitation current",
        wMechanical [rad/s] "speed of the shaft", tauElectrical [N*m] "air-gap torque",
        tauShaft [N*m] "shaft torque", Ta [K] "temperature of the armature heat port",
        Qa [W] "heat flow into the machine at the armature heat port",
        Tse [K] "temperature of the series excitation heat port",
        Qse [W] "heat flow into the machine at the series excitation heat port";
    assert ViNominal > 0 "VaNominal has to be > (Ra + Re)*IaNominal";
    pole pin_ap = (v_ap, flow i_ap) at top;
    pole pin_an = (v_an, flow i_an) at top;
    pole pin_ep = (v_ep, flow i_ep) at left;
    pole pin_en = (v_en, flow i_en) at left;
    pole flange = (phi, flow tau_flange) at right;
    pole heatPortArmature = (Ta, flow Qa) at bottom;
    pole heatPortSeriesExcitation = (Tse, flow Qse) at bottom;
    electrical.Resistor ra(R = Ra, T_ref = TaRef, alpha = alphaRef, useHeatPort = useThermalPort,
                           T = TaOperational);
    electrical.Inductor la(L = La);
    electrical.Resistor re(R = Re, T_ref = TeRef, alpha = alphaRefe, useHeatPort = useThermalPort,
                           T = TeOperational);
    AirGapDC airGapDC(turnsRatio = turnsRatio, Le = Lme, Lesigma = Le*sigmae);
    rotational.Inertia inertiaRotor(J = Jr);
    connect(pin_ap, ra.p);
    connect(ra.n, la.p);
    connect(la.n, airGapDC.pin_ap);
    connect(airGapDC.pin_an, pin_an);
    connect(pin_ep, re.p);
    connect(re.n, airGapDC.pin_ep);
    connect(airGapDC.pin_en, pin_en);
    connect(airGapDC.flange, inertiaRotor.flange_a);
    connect(inertiaRotor.flange_b, flange);
    connect(ra.heatPort, heatPortArmature);
    connect(re.heatPort, heatPortSeriesExcitation);
    va = v_ap - v_an;
    ia = la.i;
    ve = v_ep - v_en;
    ie = i_ep;
    wMechanical = inertiaRotor.w;
    tauElectrical = airGapDC.tauElectrical;
    tauShaft = -tau_flange;
}
