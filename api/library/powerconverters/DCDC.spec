// Modelica.Electrical.PowerConverters.DCDC: DC/DC converters of ideal semiconductors, and
// their control (powerconverters.DCDC.Control). Side 1 (dc_p1, dc_n1) is the input, side 2
// (dc_p2, dc_n2) the output; `vDC1 = dc_p1.v - dc_n1.v`, `iDC1` the current into dc_p1,
// `powerDC1 = vDC1*iDC1`, and likewise on side 2. Every converter has the MSL's enable logic:
// a firing signal is passed on while `enable` holds, `constantEnable` where
// `useConstantEnable` (the default); and the optional heat port of its semiconductors.

package powerconverters.DCDC;

import electrical;
import "DCAC.spec";
import "DCDC/Control.spec";

/// A step-down chopper (the MSL's DCDC.ChopperStepDown): a GTO thyristor `transistor` from
/// dc_p1 to dc_p2, fired by `fire_p`, and the free-wheeling diode `diode` from dc_n1 to dc_p2;
/// dc_n1 joined to dc_n2. Fired for the share d of each period, its output averages d*vDC1.
component ChopperStepDown {
    param RonTransistor = 1e-05 [Ohm] "transistor closed resistance";
    param GoffTransistor = 1e-05 [S] "transistor opened conductance";
    param VkneeTransistor = 0 [V] "transistor threshold voltage";
    param RonDiode = 1e-05 [Ohm] "closed diode resistance";
    param GoffDiode = 1e-05 [S] "opened diode conductance";
    param VkneeDiode = 0 [V] "diode forward threshold voltage";
    const Boolean useHeatPort = false "= true, if heatPort is enabled";
    param T = 293.15 [K] "fixed device temperature if useHeatPort = false";
    const Boolean useConstantEnable = true "use constantEnable instead of the input enable";
    param Boolean constantEnable = true "constant enabling of the firing signal";
    const nHeat = (if useHeatPort then 1 else 0);
    const nConstantEnable = (if useConstantEnable then 1 else 0);
    discrete Boolean fire_p [1] "firing signal of the transistor (the input)",
        enable [1] "enables the firing signal (the input, without useConstantEnable)";
    var v_p1 [V], i_p1 [A], v_n1 [V], i_n1 [A], v_p2 [V], i_p2 [A], v_n2 [V], i_n2 [A],
        vDC1 [V] "DC voltage side 1", iDC1 [A] "DC current side 1",
        powerDC1 [W] "DC power side 1", vDC2 [V] "DC voltage side 2",
        iDC2 [A] "DC current side 2", powerDC2 [W] "DC power side 2",
        LossPower [W] "loss power of the semiconductors", heatPort_T [K], heatPort_Q_flow [W];
    pole dc_p1 = (v_p1, flow i_p1) at left;
    pole dc_n1 = (v_n1, flow i_n1) at left;
    pole dc_p2 = (v_p2, flow i_p2) at right;
    pole dc_n2 = (v_n2, flow i_n2) at right;
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    electrical.IdealGTOThyristor transistor(useHeatPort = useHeatPort, T = T, Ron = RonTransistor,
                                            Goff = GoffTransistor, Vknee = VkneeTransistor);
    electrical.IdealDiode diode(useHeatPort = useHeatPort, T = T, Ron = RonDiode,
                                Goff = GoffDiode, Vknee = VkneeDiode);
    vDC1 = v_p1 - v_n1;
    iDC1 = i_p1;
    powerDC1 = vDC1*iDC1;
    vDC2 = v_p2 - v_n2;
    iDC2 = i_p2;
    powerDC2 = vDC2*iDC2;
    for k in 1:nConstantEnable { enable = constantEnable; }
    transistor.fire = fire_p and enable;
    LossPower = diode.LossPower + transistor.LossPower;
    connect(diode.n, transistor.n);
    connect(transistor.n, dc_p2);
    connect(dc_p1, transistor.p);
    connect(dc_n1, diode.p);
    connect(dc_n1, dc_n2);
    for k in 1:nHeat { connect(transistor.heatPort, heatPort); connect(diode.heatPort, heatPort); }
    for k in 1:1 - nHeat { heatPort_T = T; }
}

/// A step-up chopper (the MSL's DCDC.ChopperStepUp): a GTO thyristor `transistor` across side
/// 1, fired by `fire_p`, and the diode `diode` from dc_p1 to dc_p2; dc_n1 joined to dc_n2. Fed
/// through an inductor and fired for the share d of each period, it lifts its output to
/// vDC1/(1 - d) on average.
component ChopperStepUp {
    param RonTransistor = 1e-05 [Ohm] "transistor closed resistance";
    param GoffTransistor = 1e-05 [S] "transistor opened conductance";
    param VkneeTransistor = 0 [V] "transistor threshold voltage";
    param RonDiode = 1e-05 [Ohm] "closed diode resistance";
    param GoffDiode = 1e-05 [S] "opened diode conductance";
    param VkneeDiode = 0 [V] "diode forward threshold voltage";
    const Boolean useHeatPort = false "= true, if heatPort is enabled";
    param T = 293.15 [K] "fixed device temperature if useHeatPort = false";
    const Boolean useConstantEnable = true "use constantEnable instead of the input enable";
    param Boolean constantEnable = true "constant enabling of the firing signal";
    const nHeat = (if useHeatPort then 1 else 0);
    const nConstantEnable = (if useConstantEnable then 1 else 0);
    discrete Boolean fire_p [1] "firing signal of the transistor (the input)",
        enable [1] "enables the firing signal (the input, without useConstantEnable)";
    var v_p1 [V], i_p1 [A], v_n1 [V], i_n1 [A], v_p2 [V], i_p2 [A], v_n2 [V], i_n2 [A],
        vDC1 [V] "DC voltage side 1", iDC1 [A] "DC current side 1",
        powerDC1 [W] "DC power side 1", vDC2 [V] "DC voltage side 2",
        iDC2 [A] "DC current side 2", powerDC2 [W] "DC power side 2",
        LossPower [W] "loss power of the semiconductors", heatPort_T [K], heatPort_Q_flow [W];
    pole dc_p1 = (v_p1, flow i_p1) at left;
    pole dc_n1 = (v_n1, flow i_n1) at left;
    pole dc_p2 = (v_p2, flow i_p2) at right;
    pole dc_n2 = (v_n2, flow i_n2) at right;
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    electrical.IdealGTOThyristor transistor(useHeatPort = useHeatPort, T = T, Ron = RonTransistor,
                                            Goff = GoffTransistor, Vknee = VkneeTransistor);
    electrical.IdealDiode diode(useHeatPort = useHeatPort, T = T, Ron = RonDiode,
                                Goff = GoffDiode, Vknee = VkneeDiode);
    vDC1 = v_p1 - v_n1;
    iDC1 = i_p1;
    powerDC1 = vDC1*iDC1;
    vDC2 = v_p2 - v_n2;
    iDC2 = i_p2;
    powerDC2 = vDC2*iDC2;
    for k in 1:nConstantEnable { enable = constantEnable; }
    transistor.fire = fire_p and enable;
    LossPower = diode.LossPower + transistor.LossPower;
    connect(dc_p1, transistor.p, diode.p);
    connect(dc_n1, transistor.n);
    connect(diode.n, dc_p2);
    connect(dc_n1, dc_n2);
    for k in 1:nHeat { connect(transistor.heatPort, heatPort); connect(diode.heatPort, heatPort); }
    for k in 1:1 - nHeat { heatPort_T = T; }
}

/// An H bridge, the four-quadrant DC/DC converter (the MSL's DCDC.HBridge): two half bridges
/// (`powerconverters.DCAC.SinglePhase2Level`) between dc_p1 and dc_n1, `inverter_p` driving
/// dc_p2 by `fire_p`, `inverter_n` driving dc_n2 by `fire_n`, each leg's lower transistor
/// fired by the negation; fired by a PWM's `fire` and `notFire` of duty cycle d, the output
/// averages (2*d - 1)*vDC1.
component HBridge {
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
    discrete Boolean fire_p [1] "firing signal of the positive potential leg (the input)",
        fire_n [1] "firing signal of the negative potential leg (the input)",
        enable [1] "enables the firing signals (the input, without useConstantEnable)";
    var v_p1 [V], i_p1 [A], v_n1 [V], i_n1 [A], v_p2 [V], i_p2 [A], v_n2 [V], i_n2 [A],
        vDC1 [V] "DC voltage side 1", iDC1 [A] "DC current side 1",
        powerDC1 [W] "DC power side 1", vDC2 [V] "DC voltage side 2",
        iDC2 [A] "DC current side 2", powerDC2 [W] "DC power side 2",
        LossPower [W] "loss power of the semiconductors", heatPort_T [K], heatPort_Q_flow [W];
    pole dc_p1 = (v_p1, flow i_p1) at left;
    pole dc_n1 = (v_n1, flow i_n1) at left;
    pole dc_p2 = (v_p2, flow i_p2) at right;
    pole dc_n2 = (v_n2, flow i_n2) at right;
    pole heatPort = (heatPort_T, flow heatPort_Q_flow) at bottom;
    powerconverters.DCAC.SinglePhase2Level inverter_p(
        RonTransistor = RonTransistor, GoffTransistor = GoffTransistor,
        VkneeTransistor = VkneeTransistor, RonDiode = RonDiode, GoffDiode = GoffDiode,
        VkneeDiode = VkneeDiode, useHeatPort = useHeatPort, T = T);
    powerconverters.DCAC.SinglePhase2Level inverter_n(
        RonTransistor = RonTransistor, GoffTransistor = GoffTransistor,
        VkneeTransistor = VkneeTransistor, RonDiode = RonDiode, GoffDiode = GoffDiode,
        VkneeDiode = VkneeDiode, useHeatPort = useHeatPort, T = T);
    vDC1 = v_p1 - v_n1;
    iDC1 = i_p1;
    powerDC1 = vDC1*iDC1;
    vDC2 = v_p2 - v_n2;
    iDC2 = i_p2;
    powerDC2 = vDC2*iDC2;
    for k in 1:nConstantEnable { enable = constantEnable; }
    inverter_p.fire_p = fire_p and enable;
    inverter_p.fire_n = not (fire_p and enable);
    inverter_n.fire_p = fire_n and enable;
    inverter_n.fire_n = not (fire_n and enable);
    LossPower = inverter_p.LossPower + inverter_n.LossPower;
    connect(dc_p1, inverter_p.dc_p, inverter_n.dc_p);
    connect(dc_n1, inverter_p.dc_n, inverter_n.dc_n);
    connect(inverter_p.ac, dc_p2);
    connect(inverter_n.ac, dc_n2);
    for k in 1:nHeat { connect(inverter_p.heatPort, heatPort); connect(inverter_n.heatPort, heatPort); }
    for k in 1:1 - nHeat { heatPort_T = T; }
}
