// Modelica.Electrical.PowerConverters.DCAC: DC/AC converters of ideal semiconductors.

package powerconverters.DCAC;

import electrical;

/// A single-phase two-level half bridge (the MSL's DCAC.SinglePhase2Level): the GTO thyristor
/// `transistor_p` from dc_p to ac fired by `fire_p`, `transistor_n` from ac to dc_n fired by
/// `fire_n`, each with a free-wheeling diode across it; the enable logic and the optional heat
/// port as the DC/DC converters have them. `vDC = dc_p.v - dc_n.v`, `iDC` into dc_p, and the
/// AC side's `vAC = ac.v`, `iAC` into ac.
component SinglePhase2Level {
    param RonTransistor = 1e-05 [Ohm] "transistor closed resistance";
    param GoffTransistor = 1e-05 [S] "transistor opened conductance";
    param VkneeTransistor = 0 [V] "transistor threshold voltage";
    param RonDiode = 1e-05 [Ohm] "diode closed resistance";
    param GoffDiode = 1e-05 [S] "diode opened conductance";
    param VkneeDiode = 0 [V] "diode threshold voltage";
    const Boolean useHeatPort = false "= true, if heatPort is enabled";
    param T = 293.15 [K] "fixed device temperature if useHeatPort = false";
    const Boolean useConstantEnable = true "use constantEnable instead of the input enable";
    param Boolean constantEnable = true "constant enabling of the firing signals";
    const nHeat = (if useHeatPort then 1 else 0);
    const nConstantEnable = (if useConstantEnable then 1 else 0);
    discrete Boolean fire_p [1] "firing signal of the positive potential transistor (the input)",
        fire_n [1] "firing signal of the negative potential transistor (the input)",
        enable [1] "enables the firing signals (the input, without useConstantEnable)";
    var v_p [V], i_p [A], v_n [V], i_n [A], vAC [V] "AC potential", iAC [A] "AC current",
        vDC [V] "DC voltage", iDC [A] "DC current", powerDC [W] "DC power",
        powerAC [W] "AC power", LossPower [W] "loss power of the semiconductors",
        heatPort_T [K], heatPort_Q_flow [W];
    pole dc_p = (v_p, flow i_p) at left;
    pole dc_n = (v_n, flow i_n) at left;
    pole ac = (vAC, flow iAC) at right;
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    electrical.IdealGTOThyristor transistor_p(useHeatPort = useHeatPort, T = T,
        Ron = RonTransistor, Goff = GoffTransistor, Vknee = VkneeTransistor);
    electrical.IdealDiode diode_p(useHeatPort = useHeatPort, T = T, Ron = RonDiode,
                                  Goff = GoffDiode, Vknee = VkneeDiode);
    electrical.IdealGTOThyristor transistor_n(useHeatPort = useHeatPort, T = T,
        Ron = RonTransistor, Goff = GoffTransistor, Vknee = VkneeTransistor);
    electrical.IdealDiode diode_n(useHeatPort = useHeatPort, T = T, Ron = RonDiode,
                                  Goff = GoffDiode, Vknee = VkneeDiode);
    vDC = v_p - v_n;
    iDC = i_p;
    powerDC = vDC*iDC;
    powerAC = vAC*iAC;
    for k in 1:nConstantEnable { enable = constantEnable; }
    transistor_p.fire = fire_p and enable;
    transistor_n.fire = fire_n and enable;
    LossPower = transistor_p.LossPower + diode_p.LossPower + transistor_n.LossPower
                + diode_n.LossPower;
    connect(dc_p, transistor_p.p, diode_p.n);
    connect(dc_n, transistor_n.n, diode_n.p);
    connect(ac, transistor_p.n, diode_p.p, transistor_n.p, diode_n.n);
    for k in 1:nHeat {
        connect(transistor_p.heatPort, heatPort);
        connect(diode_p.heatPort, heatPort);
        connect(transistor_n.heatPort, heatPort);
        connect(diode_n.heatPort, heatPort);
    }
    for k in 1:1 - nHeat { heatPort_T = T; }
}
